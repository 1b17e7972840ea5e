// Ear clipping of OBJ n-gons (scenes/polygon_triangulation.h) against the polygon's own
// geometry: n - 2 triangles whose areas sum to the polygon's (shoelace), each wound the
// polygon's way and lying inside it, in any plane and either winding.
#include "scenes/polygon_triangulation.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace pbgi;

namespace {

using Outline = std::vector<vec2>;

double shoelace(const Outline& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dvec3 u(p[i], 0.0), v(p[(i + 1) % p.size()], 0.0);
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}

bool inside(const Outline& p, const glm::dvec2& q) {  // even-odd rule
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    if ((p[i].y > q.y) != (p[j].y > q.y) && q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x) in = !in;
  return in;
}

// The outline placed in 3D by an orthonormal frame (u, v, n): n is its front for a
// counter-clockwise outline.
std::vector<vec3> placed(const Outline& p, const vec3& u, const vec3& v) {
  std::vector<vec3> out;
  for (const vec2& c : p) out.push_back(vec3(1, 2, 3) + c.x * u + c.y * v);
  return out;
}

void check(const Outline& outline) {
  CAPTURE(outline.size());
  const vec3 frames[][2] = {{vec3(1, 0, 0), vec3(0, 1, 0)},
                            {vec3(0, 0, 1), vec3(1, 0, 0)},
                            {glm::normalize(vec3(1, 1, 0)), glm::normalize(vec3(-1, 1, 1))}};
  for (const auto& f : frames) {
    const vec3 u = f[0], v = glm::normalize(f[1] - glm::dot(f[1], f[0]) * f[0]);
    const vec3 front = glm::cross(u, v);
    for (bool reversed : {false, true}) {
      Outline p = outline;
      if (reversed) std::reverse(p.begin(), p.end());
      const std::vector<vec3> corners = placed(p, u, v);
      const std::vector<std::uint32_t> t = scenes::triangulate_polygon(corners);
      REQUIRE(t.size() == 3 * (p.size() - 2));
      double area = 0;
      for (std::size_t k = 0; k < t.size(); k += 3) {
        const dvec3 a(corners[t[k]]), b(corners[t[k + 1]]), c(corners[t[k + 2]]);
        const dvec3 n = glm::cross(b - a, c - a);
        const double signed_area = 0.5 * glm::dot(n, dvec3(front));
        area += signed_area;
        // Corners that are collinear in the plane (an L's reflex corner on the diagonal) are
        // not quite so once rotated into float coordinates: a sliver of either winding is fine.
        if (std::abs(signed_area) < 1e-6 * std::abs(shoelace(p))) continue;
        CHECK((reversed ? -signed_area : signed_area) > 0);  // wound as the polygon
        const glm::dvec2 centre = (glm::dvec2(p[t[k]]) + glm::dvec2(p[t[k + 1]]) + glm::dvec2(p[t[k + 2]])) / 3.0;
        CHECK(inside(p, centre));
      }
      CHECK(area == doctest::Approx(shoelace(p)).epsilon(1e-5));
    }
  }
}

}  // namespace

TEST_CASE("Polygon triangulation: convex polygons are fans of n - 2 triangles of the polygon's area") {
  check({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  check({{0, 0}, {2, 0}, {3, 1}, {1.5f, 2.5f}, {0, 1}});
}

TEST_CASE("Polygon triangulation: concave polygons are cut inside their outline") {
  check({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});  // L
  check({{0, 0}, {1, 0}, {0.2f, 0.5f}, {1, 1}, {0, 1}});     // a dart's notch
  // A comb: five teeth along the top, reflex corners between them
  Outline comb{{0, 0}, {9, 0}, {9, 3}};
  for (int k = 4; k >= 0; --k) {
    comb.push_back({2.0f * k, 3});
    if (k > 0) comb.push_back({2.0f * k, 1}), comb.push_back({2.0f * k - 1, 1}), comb.push_back({2.0f * k - 1, 3});
  }
  check(comb);
  // A star: 7 points, every other corner reflex
  Outline star;
  for (int i = 0; i < 14; ++i) {
    const float r = i % 2 == 0 ? 2.0f : 0.7f;
    const double c[14][2] = {{1, 0}, {0.9009688679, 0.4338837391}, {0.6234898019, 0.7818314825},
                             {0.2225209340, 0.9749279122}, {-0.2225209340, 0.9749279122}, {-0.6234898019, 0.7818314825},
                             {-0.9009688679, 0.4338837391}, {-1, 0}, {-0.9009688679, -0.4338837391},
                             {-0.6234898019, -0.7818314825}, {-0.2225209340, -0.9749279122}, {0.2225209340, -0.9749279122},
                             {0.6234898019, -0.7818314825}, {0.9009688679, -0.4338837391}};
    star.push_back({r * static_cast<float>(c[i][0]), r * static_cast<float>(c[i][1])});
  }
  check(star);
}

TEST_CASE("Polygon triangulation: collinear corners give no zero-area triangle") {
  const std::vector<vec3> line{vec3(0), vec3(1, 0, 0), vec3(2, 0, 0)};
  CHECK(scenes::triangulate_polygon(line).empty());
  // A square with a corner in the middle of one edge: its fan without the flat triangle
  const std::vector<vec3> square{vec3(0), vec3(1, 0, 0), vec3(2, 0, 0), vec3(2, 2, 0), vec3(0, 2, 0)};
  const std::vector<std::uint32_t> t = scenes::triangulate_polygon(square);
  for (std::size_t k = 0; k < t.size(); k += 3) {
    const vec3 n = glm::cross(square[t[k + 1]] - square[t[k]], square[t[k + 2]] - square[t[k]]);
    CHECK(n.z > 0);
  }
  CHECK(t.size() == 6);
}

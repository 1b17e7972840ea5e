// Scenes with closed-form answers for the path tracer's tests: an inward-facing cube, quads and
// polygonal disks, and the statistics of an image's mean.
#pragma once

#include <cmath>
#include <vector>

#include "core/image.h"
#include "scenes/scene.h"

namespace pbgi::reference::test {

// A primitive from a triangle fan around `centre` through `rim` (counter-clockwise seen from
// the side `normal` points to), with flat normals.
inline scenes::Primitive fan(const vec3& centre, const std::vector<vec3>& rim, const vec3& normal, std::uint32_t material) {
  scenes::Primitive p;
  p.name = "fan";
  p.material = material;
  p.positions.push_back(centre);
  for (const vec3& r : rim) p.positions.push_back(r);
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    p.normals.push_back(normal);
    p.tangents.push_back(vec4(1, 0, 0, 1));
  }
  const auto n = static_cast<std::uint32_t>(rim.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t a = 1 + i, b = 1 + (i + 1) % n;
    if (glm::dot(glm::cross(p.positions[a] - centre, p.positions[b] - centre), normal) < 0) std::swap(a, b);
    p.indices.insert(p.indices.end(), {0, a, b});
  }
  return p;
}

// A square of half side `half` in the plane y = height, facing +y (up) or -y.
inline scenes::Primitive horizontal_square(float height, float half, bool up, std::uint32_t material) {
  const std::vector<vec3> rim = {{-half, height, -half}, {half, height, -half}, {half, height, half}, {-half, height, half}};
  return fan(vec3(0, height, 0), rim, vec3(0, up ? 1.0f : -1.0f, 0), material);
}

// A regular n-gon of circumradius r in the plane y = height, facing -y (down). Its area is
// (n / 2) r^2 sin(2 pi / n), within 2 pi^2 / (3 n^2) of the disk's.
inline scenes::Primitive horizontal_disk_down(float height, float r, int n, std::uint32_t material) {
  std::vector<vec3> rim;
  for (int i = 0; i < n; ++i) {
    // (std::cos is fine in a test's geometry: no test compares these bits across machines)
    const double a = 2.0 * 3.14159265358979323846 * i / n;
    rim.push_back(vec3(static_cast<float>(r * std::cos(a)), height, static_cast<float>(r * std::sin(a))));
  }
  return fan(vec3(0, height, 0), rim, vec3(0, -1, 0), material);
}

// Six inward-facing faces of the cube [-1, 1]^3, single-sided, material 0.
inline scenes::Scene inward_cube() {
  scenes::Scene scene;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f}) {
      vec3 n(0.0f), u(0.0f), v(0.0f);
      n[axis] = -side;
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      const vec3 c = -n;
      scene.primitives.push_back(fan(c, {c - u - v, c + u - v, c + u + v, c - u + v}, n, 0));
    }
  return scene;
}

// An orthographic camera at `eye` looking straight down (-y), image +x to the right.
inline scenes::Camera looking_down(const vec3& eye, float half_height) {
  scenes::Camera camera;
  camera.type = scenes::Camera::Type::Orthographic;
  camera.xmag = camera.ymag = half_height;
  camera.znear = 0.001f;
  camera.zfar = 100.0f;
  // Columns: x = +x, y = -z (the image's up), z = +y (the camera looks along its -z = -y)
  camera.camera_to_world = mat4(vec4(1, 0, 0, 0), vec4(0, 0, -1, 0), vec4(0, 1, 0, 0), vec4(eye, 1));
  return camera;
}

// The mean of channel c over the image's pixels and the standard error of that mean (the
// pixels are independent estimates: each has its own random streams).
struct MeanEstimate {
  double mean = 0, standard_error = 0, min = 0;
};
inline MeanEstimate channel_mean(const Image& image, int c) {
  MeanEstimate e;
  const double n = static_cast<double>(image.pixels.size());
  double sum = 0, sum2 = 0;
  e.min = image.pixels[0][c];
  for (const vec3& p : image.pixels) {
    sum += p[c];
    sum2 += static_cast<double>(p[c]) * p[c];
    e.min = std::min(e.min, static_cast<double>(p[c]));
  }
  e.mean = sum / n;
  const double variance = std::max(0.0, (sum2 - sum * sum / n) / (n - 1));
  e.standard_error = std::sqrt(variance / n);
  return e;
}

}  // namespace pbgi::reference::test

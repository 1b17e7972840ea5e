// tests SubdivisionSurface::refine_uniform against OpenSubdiv's reference refinements in
// tests/assets/opensubdiv/baseline. A baseline file `<shape>_levelN.obj` holds the cage after
// N + 1 uniform refinements (level0 is one refinement: catmark_cube's has 24 faces), written in
// another vertex order, so they are compared as point sets (to 1e-6) and faces as sets of points.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "../scenes_test_util.h"
#include "subdivision_test_util.h"

using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;

namespace {

// A baseline file is a plain OBJ polygon mesh: read it with the cage reader (bilinear, so no
// scheme rule applies) and keep only the points and faces.
ControlMesh read_baseline(const std::string& shape, int file_level) {
  Cage cage = read_obj_cage_file(kOsdAssets + "/baseline/" + shape + "_level" + std::to_string(file_level) + ".obj", ignore_warning,
                                 Scheme::Bilinear);
  return ControlMesh{cage.positions, cage.face_sizes, cage.face_vertices};
}

// For each point of `expected`, the index of the point of `actual` within `tolerance` of it, each
// used once; fails (returns empty) when a point has no partner.
std::vector<int> match_points(const std::vector<pbgi::dvec3>& expected, const std::vector<pbgi::dvec3>& actual, double tolerance) {
  std::vector<int> partner(expected.size(), -1);
  std::vector<bool> used(actual.size(), false);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    for (std::size_t j = 0; j < actual.size(); ++j) {
      if (used[j]) continue;
      const pbgi::dvec3 d = expected[i] - actual[j];
      if (std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)}) <= tolerance) {
        partner[i] = static_cast<int>(j);
        used[j] = true;
        break;
      }
    }
    if (partner[i] < 0) return {};
  }
  return partner;
}

// Each face as its sorted vertex indices, after renaming vertices by `rename` (identity if empty).
std::vector<std::vector<int>> face_sets(const ControlMesh& mesh, const std::vector<int>& rename) {
  std::vector<std::vector<int>> faces;
  for (int f = 0, o = 0; f < mesh.face_count(); o += mesh.face_sizes[f++]) {
    std::vector<int> face;
    for (int i = 0; i < mesh.face_sizes[f]; ++i) face.push_back(rename.empty() ? mesh.face_vertices[o + i] : rename[mesh.face_vertices[o + i]]);
    std::sort(face.begin(), face.end());
    faces.push_back(face);
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace

TEST_CASE("Uniform refinement: levels 1-3 match OpenSubdiv's baselines as point and face sets") {
  const std::vector<std::string> shapes = {"bilinear_cube",  "catmark_cube", "catmark_cube_corner0", "catmark_cube_creases0",
                                           "catmark_cube_creases1", "catmark_tent", "loop_cube", "loop_cube_creases0"};
  for (const std::string& shape : shapes) {
    const SubdivisionSurface surface(shape_cage(shape));
    for (int level = 1; level <= 3; ++level) {
      CAPTURE(shape);
      CAPTURE(level);
      const ControlMesh refined = surface.refine_uniform(level);
      const ControlMesh baseline = read_baseline(shape, level - 1);
      REQUIRE(refined.positions.size() == baseline.positions.size());
      REQUIRE(refined.face_count() == baseline.face_count());
      const std::vector<int> partner = match_points(baseline.positions, refined.positions, 1e-6);
      REQUIRE(partner.size() == baseline.positions.size());
      CHECK(face_sets(baseline, partner) == face_sets(refined, {}));
    }
  }
}

TEST_CASE("Uniform refinement: the baselines' level numbering is one refinement behind") {
  // The check above would pass with the wrong numbering only if refinement changed nothing.
  const SubdivisionSurface surface(shape_cage("catmark_cube"));
  CHECK(surface.refine_uniform(1).face_count() == read_baseline("catmark_cube", 0).face_count());
  CHECK(surface.refine_uniform(0).face_count() * 4 == read_baseline("catmark_cube", 0).face_count());
}

TEST_CASE("Uniform refinement: level 0 is the cage, and levels out of range are an error") {
  const SubdivisionSurface surface(cube_cage());
  const ControlMesh level0 = surface.refine_uniform(0);
  CHECK(level0.positions == surface.cage().positions);
  CHECK(level0.face_vertices == surface.cage().face_vertices);
  CHECK(pbgi::scenes::test::error_of([&] { surface.refine_uniform(9); }) == "cube.obj: subdivision level 9 is out of range (0 to 8)");
  CHECK(pbgi::scenes::test::error_of([&] { surface.refine_uniform(-1); }) != "");
}

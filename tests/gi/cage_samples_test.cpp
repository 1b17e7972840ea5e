// tests gi/cage_samples.h and scenes/subdivision/cage_gi_builder.h: GI on the cage (slide 18):
// one sample per cage face, values carried to the tessellated vertices exactly for constants and
// continuously across faces, and the renderer's solve on the cage against the solve on the
// tessellated vertices; the fourth colour (subsurface) computed on the cage samples and carried
// the same way.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "core/thread_pool.h"
#include "gi/cage_samples.h"
#include "gi/subsurface.h"
#include "scenes/subsurface_material.h"
#include "scenes/subdivision/cage_gi_builder.h"
#include "scenes/subdivision/cage_scene.h"
#include "shading/renderer.h"
#include "../scenes/subdivision/subdivision_test_util.h"

using namespace pbgi;
using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;

namespace {

// A value per face that jumps between neighbours: a hash of the face index.
gi::SampleIrradiance face_value(int face) {
  gi::SampleIrradiance v;
  const unsigned h = static_cast<unsigned>(face) * 2654435761u;
  for (int k = 0; k < 3; ++k) v.ir[k] = vec3(static_cast<float>((h >> (3 * k)) % 17), 1.0f + k, static_cast<float>(face % 5));
  return v;
}

// Rates that differ between neighbouring edges, 1 to 4.
EdgeRates mixed_rates(const SubdivisionSurface& surface) {
  EdgeRates rates(surface.refiner().GetLevel(0).GetNumEdges());
  for (std::size_t e = 0; e < rates.size(); ++e) rates[e] = 1 + static_cast<int>(e * 7 % 4);
  return rates;
}

}  // namespace

TEST_CASE("Cage samples: one per cage face, none on holes, weights of every row sum to 1") {
  for (const std::string shape : {"catmark_torus", "catmark_pawn", "loop_cube", "catmark_fan", "catmark_hole_test1"}) {
    CAPTURE(shape);
    const SubdivisionSurface surface(shape_cage(shape));
    const TessellatedMesh mesh = tessellate_limit(surface, uniform_edge_rates(surface, 3));
    const scenes::CageGi gi = build_cage_gi(surface, mesh);
    CHECK(gi.samples.size() == surface.cage().face_count() - surface.cage().holes.size());
    CHECK(gi.to_cage_vertices.rows() == surface.cage().positions.size());
    CHECK(gi.to_render_vertices.rows() == mesh.positions.size());
    double sample_area = 0.0, mesh_area = 0.0;
    for (const auto& s : gi.samples) {
      CHECK(s.area > 0.0f);
      CHECK(std::fabs(glm::length(s.normal) - 1.0f) < 1e-5f);
      sample_area += s.area;
    }
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const dvec3& a = mesh.positions[mesh.indices[3 * t]];
      mesh_area += 0.5 * glm::length(glm::cross(mesh.positions[mesh.indices[3 * t + 1]] - a, mesh.positions[mesh.indices[3 * t + 2]] - a));
    }
    // Both approximate the limit area (rate 4 per face against rate 3 over the surface).
    CHECK(std::fabs(sample_area - mesh_area) < 0.03 * mesh_area);
    for (const scenes::SparseRows* rows : {&gi.to_cage_vertices, &gi.to_render_vertices})
      for (std::size_t r = 0; r < rows->rows(); ++r) {
        if (rows->offsets[r] == rows->offsets[r + 1]) continue;  // a vertex of holes only
        double sum = 0.0;
        for (std::uint32_t i = rows->offsets[r]; i < rows->offsets[r + 1]; ++i) sum += rows->weights[i];
        CHECK(std::fabs(sum - 1.0) < 1e-12);
      }
  }
}

TEST_CASE("Cage samples: a constant per-face value is carried exactly to every tessellated vertex") {
  for (const std::string shape : {"catmark_pawn", "catmark_cube_creases1", "loop_cube_creases0"}) {
    CAPTURE(shape);
    const SubdivisionSurface surface(shape_cage(shape));
    const scenes::CageGi gi = build_cage_gi(surface, tessellate_limit(surface, mixed_rates(surface)));
    gi::SampleIrradiance c;
    c.ir[0] = vec3(0.3f, 1.7f, 12.5f);
    c.ir[1] = vec3(0.1f, 0.2f, 0.7f);
    c.ir[2] = vec3(3.0f, 1e-3f, 0.0f);
    const std::vector<gi::SampleIrradiance> carried = carry_to_vertices(gi, std::vector<gi::SampleIrradiance>(gi.samples.size(), c));
    const vec3 sss(0.25f, 3.5f, 1e-4f);
    const std::vector<vec3> carried_sss = gi::carry_to_vertices(gi, std::vector<vec3>(gi.samples.size(), sss));
    int inexact = 0;
    for (const auto& v : carried)
      for (int k = 0; k < 3; ++k) inexact += v.ir[k] != c.ir[k] ? 1 : 0;
    for (const vec3& v : carried_sss) inexact += v != sss ? 1 : 0;
    CHECK(carried_sss.size() == carried.size());
    CHECK(inexact == 0);
  }
}

TEST_CASE("Cage samples: carried values are continuous: tessellated vertices at one point get identical values") {
  for (const std::string shape : {"catmark_pawn", "catmark_torus_creases0", "loop_cube"}) {
    CAPTURE(shape);
    const SubdivisionSurface surface(shape_cage(shape));
    const TessellatedMesh mesh = tessellate_limit(surface, mixed_rates(surface));
    const scenes::CageGi gi = build_cage_gi(surface, mesh);
    std::vector<gi::SampleIrradiance> per_face;
    for (const auto& s : gi.samples) per_face.push_back(face_value(s.face));
    const std::vector<gi::SampleIrradiance> carried = carry_to_vertices(gi, per_face);
    // Vertices by the exact bits of their position: every face's copy of a shared point.
    std::map<std::tuple<double, double, double>, std::size_t> first;
    int shared = 0, different = 0;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const dvec3& p = mesh.positions[v];
      const auto [it, inserted] = first.emplace(std::make_tuple(p.x, p.y, p.z), v);
      if (inserted) continue;
      ++shared;
      for (int k = 0; k < 3; ++k) different += carried[v].ir[k] != carried[it->second].ir[k] ? 1 : 0;
    }
    CHECK(shared > 0);
    CHECK(different == 0);
  }
}

namespace {

shading::SolvedScene solve_pawn(bool on_cage, unsigned threads) {
  CageSceneOptions options;
  options.uniform_rate = 1;
  options.gi_on_cage = on_cage;
  const CageShot shot = cage_shot(kOsdAssets + "/shapes/catmark_pawn.obj", 1.0f, 128, options, ignore_warning);
  shading::RenderSettings settings;
  // Every tessellated vertex (4 per cage quad, 2 352) is a sample when GI is not on the cage;
  // the area light's samples take the rest of the budget.
  settings.target_samples = 3500;
  ThreadPool pool(threads);
  return shading::solve_scene(shot.scene, settings, pool);
}

double mean_irradiance(const gi::SampleIrradiance& v) { return (v.ir[0].y + v.ir[1].y + v.ir[2].y) / 3.0; }

}  // namespace

TEST_CASE("Cage samples: the pawn solved on its cage: sample count, threads, and the error against GI on the tessellated vertices") {
  const shading::SolvedScene cage = solve_pawn(true, 1);
  const shading::SolvedScene cage_threads = solve_pawn(true, 3);
  const shading::SolvedScene vertices = solve_pawn(false, 2);
  const std::size_t faces = shape_cage("catmark_pawn").face_count();
  REQUIRE(cage.sampled.cages.size() == 1);
  // The solve: the cage's faces, plus the area light's samples (primitive 1's vertices).
  CHECK(cage.sampled.solve_samples.size() == faces + cage.sampled.primitives[1].positions.size());
  CHECK(cage.irradiance.size() == cage_threads.irradiance.size());
  int thread_differences = 0;
  for (std::size_t i = 0; i < cage.irradiance.size(); ++i)
    for (int k = 0; k < 3; ++k) thread_differences += cage.irradiance[i].ir[k] != cage_threads.irradiance[i].ir[k] ? 1 : 0;
  CHECK(thread_differences == 0);

  // The same tessellated vertices, lit through the cage and solved directly.
  const std::size_t n = cage.sampled.primitives[0].positions.size();
  REQUIRE(vertices.sampled.primitives[0].positions.size() == n);
  double error = 0.0, total = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    const double a = mean_irradiance(cage.irradiance[v]), b = mean_irradiance(vertices.irradiance[v]);
    error += std::fabs(a - b);
    total += b;
  }
  const double relative = error / total;
  std::printf("cage GI on catmark_pawn, rate 1: %zu cage samples against %zu vertex samples; mean |E_cage - E_vertices| / mean E = %.4f\n",
              faces, n, relative);
  CHECK(total > 0.0);
  // Measured 0.16 at rate 2 and target 8000 (the figure in docs/subdivision.md): 588 disks resolve the
  // pawn's self-shadowing more coarsely than thousands. A wrong area or frame is far off.
  CHECK(relative < 0.25);
}

TEST_CASE("Cage samples: a translucent cage's subsurface colour is the dipole gather on its face samples, carried by the stencils") {
  CageSceneOptions options;
  options.uniform_rate = 2;
  CageShot shot = cage_shot(kOsdAssets + "/shapes/catmark_pawn.obj", 1.0f, 128, options, ignore_warning);
  // A mean free path of a tenth of the pawn's height, so light spreads over many cage faces.
  const scenes::Bounds bounds = cage_bounds(shape_cage("catmark_pawn"));
  const float height = bounds.hi.z - bounds.lo.z;
  scenes::Material& material = shot.scene.materials[shot.scene.primitives[0].material];
  material.subsurface = scenes::subsurface_from_mean_free_path(vec3(0.1f, 0.05f, 0.03f) * height, vec3(0.95f), 1.3f);
  shading::RenderSettings settings;
  settings.target_samples = 3500;
  ThreadPool pool(2);
  const shading::SolvedScene solved = shading::solve_scene(shot.scene, settings, pool);
  const gi::SampledScene& sampled = solved.sampled;
  REQUIRE(sampled.cages.size() == 1);
  const gi::CageCarry& cage = sampled.cages[0];
  const scenes::Primitive& pawn = sampled.primitives[cage.primitive];
  REQUIRE(cage.back_first_solve == gi::kNoBackSamples);
  const std::vector<vec3> shown = gi::subsurface_with_cages(shot.scene, sampled, solved.irradiance, solved.solve_irradiance, pool);
  REQUIRE(shown.size() == sampled.samples.size());

  // The oracle: the pawn is the only translucent primitive, so its set is its face samples alone.
  const std::size_t faces = pawn.cage_gi->samples.size();
  std::vector<gi::TranslucentSet> sets(1);
  sets[0].medium = gi::make_dipole(*material.subsurface);
  for (std::uint32_t i = 0; i < faces; ++i) sets[0].samples.push_back(i);
  const std::vector<vec3> on_faces =
      gi::subsurface_exitance(std::span<const gi::Sample>(sampled.solve_samples).subspan(cage.first_solve, faces),
                              std::span<const gi::SampleIrradiance>(solved.solve_irradiance).subspan(cage.first_solve, faces),
                              sets, pool);
  const std::vector<vec3> carried = gi::carry_to_vertices(*pawn.cage_gi, on_faces);
  REQUIRE(carried.size() == pawn.positions.size());
  int different = 0;
  double lit = 0.0, cage_total = 0.0, vertex_error = 0.0;
  // What the renderer showed before the colour was carried: the gather at the tessellated vertices.
  const std::vector<vec3> at_vertices =
      gi::subsurface_exitance(sampled.samples, solved.irradiance, gi::translucent_sets(shot.scene, sampled), pool);
  for (std::size_t v = 0; v < carried.size(); ++v) {
    const std::size_t i = sampled.first_sample[cage.primitive] + v;
    different += shown[i] != carried[v] ? 1 : 0;
    lit += shown[i].y > 0.0f ? 1 : 0;
    cage_total += shown[i].y;
    vertex_error += std::fabs(shown[i].y - at_vertices[i].y);
  }
  CHECK(different == 0);
  CHECK(lit > 0.9 * static_cast<double>(carried.size()));
  // The two estimates of one integral, from 588 disks and from 5 292: close, not equal.
  const double relative = vertex_error / cage_total;
  std::printf("subsurface on catmark_pawn, rate 2: mean |M_cage - M_vertices| / mean M = %.4f\n", relative);
  CHECK(relative > 0.0);
  CHECK(relative < 0.3);
}

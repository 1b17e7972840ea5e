// The subsurface gather (gi/subsurface.h): it keeps the dipole's energy balance on a plane,
// keeps media apart, and gives the same bits for any thread count.
#include "gi/subsurface.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <numeric>

#include "core/thread_pool.h"
#include "gi/irradiance_error.h"
#include "gi_test_util.h"

using namespace pbgi;
using gi::test::approx_rel;

namespace {

gi::SampleIrradiance uniform_irradiance(vec3 e) { return {{e, e, e}}; }

std::vector<std::uint32_t> all_indices(std::size_t n) {
  std::vector<std::uint32_t> out(n);
  std::iota(out.begin(), out.end(), 0u);
  return out;
}

}  // namespace

TEST_CASE("Subsurface: power entering at one sample leaves a dense plane as the total diffuse reflectance") {
  // sigma_t' = 1 (mean free path 1); the three channels test three albedos.
  const vec3 albedo(0.3f, 0.5f, 0.9f);
  scenes::Subsurface medium = {vec3(1.0f) - albedo, albedo, 1.3f};
  std::vector<gi::Sample> samples;
  gi::Sample plane;
  // A 40 x 40 plane, 0.1 apart (a tenth of the mean free path), lit at one small sample.
  gi::test::add_quad(samples, vec3(0.0f), vec3(20, 0, 0), vec3(0, 20, 0), 400, 400, plane);
  gi::Sample source = plane;
  source.position = vec3(0.0f);
  source.area = 0.01f;
  samples.push_back(source);
  std::vector<gi::SampleIrradiance> irradiance(samples.size(), uniform_irradiance(vec3(0.0f)));
  irradiance.back() = uniform_irradiance(vec3(2.0f));
  // Negative light on the other samples enters nothing (clamped at 0).
  irradiance[5] = uniform_irradiance(vec3(-7.0f));
  const std::vector<gi::TranslucentSet> sets = {{gi::make_dipole(medium), all_indices(samples.size())}};
  ThreadPool pool(2);
  const std::vector<vec3> m = gi::subsurface_exitance(samples, irradiance, sets, pool);
  dvec3 power_out(0.0);
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) power_out += dvec3(m[i]) * double(samples[i].area);
  const double power_in = 2.0 * source.area;
  for (int c = 0; c < 3; ++c) {
    CAPTURE(c);
    CHECK(power_out[c] / power_in == approx_rel(gi::total_diffuse_reflectance(albedo[c], 1.3), 0.01));
  }
}

TEST_CASE("Subsurface: light stays within its material, and samples of no material get 0") {
  const std::vector<gi::Sample> samples = gi::test::random_scene(300, 11);
  std::vector<gi::SampleIrradiance> irradiance(samples.size(), uniform_irradiance(vec3(0.0f)));
  std::vector<gi::TranslucentSet> sets(2);
  sets[0].medium = gi::make_dipole(scenes::Subsurface{vec3(0.5f), vec3(2.0f), 1.3f});
  sets[1].medium = gi::make_dipole(scenes::Subsurface{vec3(0.1f, 1.0f, 3.0f), vec3(5.0f), 1.5f});
  for (std::uint32_t i = 0; i < 200; ++i) sets[i % 2].samples.push_back(i);  // 200..299: opaque
  for (std::uint32_t i = 0; i < 300; i += 2) irradiance[i] = uniform_irradiance(vec3(1.0f));  // lit: set 0 and opaque
  ThreadPool pool(2);
  const std::vector<vec3> m = gi::subsurface_exitance(samples, irradiance, sets, pool);
  for (std::uint32_t i = 0; i < 300; ++i) {
    CAPTURE(i);
    if (i < 200 && i % 2 == 0) CHECK(m[i].x > 0.0f);
    else CHECK(m[i] == vec3(0.0f));  // set 1 is unlit; the opaque samples are in no set
  }
}

TEST_CASE("Subsurface: bit-identical for 1, 2 and 5 threads") {
  const std::vector<gi::Sample> samples = gi::test::random_scene(700, 5);
  std::vector<gi::SampleIrradiance> irradiance(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    irradiance[i] = uniform_irradiance(vec3(gi::test::hash01(9, i), gi::test::hash01(10, i), gi::test::hash01(11, i)));
  std::vector<gi::TranslucentSet> sets(1);
  sets[0].medium = gi::make_dipole(scenes::Subsurface{vec3(0.2f, 0.5f, 1.0f), vec3(4.0f), 1.3f});
  sets[0].samples = all_indices(600);
  std::vector<std::vector<vec3>> results;
  for (unsigned threads : {1u, 2u, 5u}) {
    ThreadPool pool(threads);
    results.push_back(gi::subsurface_exitance(samples, irradiance, sets, pool));
  }
  for (std::size_t t = 1; t < results.size(); ++t)
    CHECK(std::memcmp(results[0].data(), results[t].data(), results[0].size() * sizeof(vec3)) == 0);
}

TEST_CASE("Subsurface: a translucent material's set holds its front and back samples, opaque ones none") {
  scenes::Scene scene;
  scenes::Material leaf = scenes::plain_material("leaf", vec3(0.5f), 0.0f, 1.0f);
  leaf.double_sided = true;
  leaf.subsurface = scenes::Subsurface{};
  scene.materials = {scenes::plain_material("opaque", vec3(0.5f), 0.0f, 1.0f), leaf};
  for (std::uint32_t material : {0u, 1u}) {
    scenes::Primitive p;
    const float x = material * 3.0f;
    p.positions = {{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}};
    p.normals.assign(3, vec3(0, 0, 1));
    p.tangents.assign(3, vec4(1, 0, 0, 1));
    p.indices = {0, 1, 2};
    p.material = material;
    scene.primitives.push_back(p);
  }
  const gi::SampledScene sampled = gi::place_samples(scene, 200, {});
  const std::vector<gi::TranslucentSet> sets = gi::translucent_sets(scene, sampled);
  REQUIRE(sets.size() == 1);
  const std::size_t vertices = sampled.primitives[1].positions.size();
  REQUIRE(sets[0].samples.size() == 2 * vertices);
  CHECK(sets[0].samples.front() == sampled.first_sample[1]);
  CHECK(sets[0].samples[vertices] == sampled.back_first_sample[1]);
  CHECK(sets[0].medium.eta == 1.3f);
}

namespace {

// A translucent square of side x side samples, its left half lit (a smooth pattern), the right
// half dark: light diffuses across the edge. The medium's reach covers the whole square.
struct LitSquare {
  std::vector<gi::Sample> samples;
  std::vector<gi::SampleIrradiance> irradiance;
  std::vector<gi::TranslucentSet> sets;
};
LitSquare lit_square(int side) {
  LitSquare s;
  const std::size_t n = static_cast<std::size_t>(side) * side;
  s.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = float(i % side) / side, y = float(i / side) / side;
    s.samples[i].position = vec3(x, y, 0.0f);
    s.samples[i].area = 1.0f / float(n);
    s.irradiance.push_back(uniform_irradiance(x < 0.5f ? vec3(1.0f + 0.5f * std::sin(7.0f * y), 1.0f, 0.5f + y)
                                                       : vec3(0.0f)));
  }
  s.sets = {{gi::make_dipole(scenes::Subsurface{vec3(0.5f, 2.0f, 8.0f), vec3(50.0f), 1.3f}), all_indices(n)}};
  return s;
}

}  // namespace

TEST_CASE("Subsurface: the AVX-512 and AVX2 profile evaluations have the bits of the scalar dipole functions") {
  // Three media (thin to dense), distances from 0 to far beyond the cut-off, disks from points to
  // wider than their distance
  std::vector<gi::DipoleRgb> media = {
      gi::make_dipole(scenes::Subsurface{vec3(0.5f, 2.0f, 8.0f), vec3(50.0f), 1.3f}),
      gi::make_dipole(scenes::Subsurface{vec3(0.002f, 0.01f, 0.05f), vec3(1.0f, 2.0f, 3.0f), 1.5f}),
      gi::make_dipole(scenes::Subsurface{vec3(20.0f, 40.0f, 80.0f), vec3(500.0f), 1.0f})};
  std::vector<double> h, rho;
  for (int i = 0; i < 4001; ++i) {
    h.push_back(i == 0 ? 0.0 : 1e-4 * std::pow(1.004, i) * (1.0 + 0.3 * gi::test::hash01(3, i)));
    rho.push_back(i % 7 == 0 ? 0.0 : 0.05 * gi::test::hash01(4, i) * (i % 3 == 0 ? 10.0 : 1.0));
  }
  std::size_t compared = 0;
  for (const gi::DipoleRgb& medium : media)
    for (gi::SubsurfaceBuild build : {gi::SubsurfaceBuild::avx2, gi::SubsurfaceBuild::avx512}) {
      CAPTURE(static_cast<int>(build));
      std::vector<double> w(3 * h.size());
      gi::subsurface_disk_integrals(build, medium, h, rho, w);
      std::size_t differ = 0;
      for (int c = 0; c < 3; ++c)
        for (std::size_t k = 0; k < h.size(); ++k) {
          const double scalar = gi::dipole_disk_integral(medium.channel[c], h[k], rho[k]);
          differ += std::memcmp(&scalar, &w[c * h.size() + k], sizeof scalar) != 0;
          ++compared;
        }
      CHECK(differ == 0);
      differ = 0;
      const std::vector<double> r(h.begin() + 1, h.end());  // (r > 0)
      std::vector<double> value(3 * r.size()), first(3 * r.size()), second(3 * r.size());
      gi::subsurface_profile_derivatives(build, medium, r, value, first, second);
      for (int c = 0; c < 3; ++c)
        for (std::size_t k = 0; k < r.size(); ++k) {
          double v, f, s2;
          gi::dipole_profile_derivatives(medium.channel[c], r[k], v, f, s2);
          const std::size_t at = c * r.size() + k;
          differ += std::memcmp(&v, &value[at], sizeof v) != 0;
          differ += std::memcmp(&f, &first[at], sizeof f) != 0;
          differ += std::memcmp(&s2, &second[at], sizeof s2) != 0;
          compared += 3;
        }
      CHECK(differ == 0);
    }
  MESSAGE(compared << " values compared");
}

TEST_CASE("Subsurface: the AVX-512, AVX2 and scalar profile code give the same bits, brute force and hierarchy") {
  // (Each build the CPU lacks falls back to the next below; this machine's builds are compared.)
  ThreadPool pool(2);
  const LitSquare square = lit_square(24);
  const std::vector<gi::Sample> scattered = gi::test::random_scene(700, 5);
  std::vector<gi::SampleIrradiance> scattered_irradiance(scattered.size());
  for (std::size_t i = 0; i < scattered.size(); ++i)
    scattered_irradiance[i] =
        uniform_irradiance(vec3(gi::test::hash01(9, i), gi::test::hash01(10, i), gi::test::hash01(11, i)));
  std::vector<gi::TranslucentSet> scattered_sets(1);
  // (A medium whose cut-off, 20 / sigma_tr beyond z_v, leaves some pairs of this scene out)
  scattered_sets[0].medium = gi::make_dipole(scenes::Subsurface{vec3(2.0f, 5.0f, 10.0f), vec3(40.0f), 1.3f});
  scattered_sets[0].samples = all_indices(600);
  for (double error : {0.0, gi::kSubsurfaceError}) {
    const std::vector<vec3> reference =
        gi::subsurface_exitance(square.samples, square.irradiance, square.sets, pool, error, gi::SubsurfaceBuild::scalar);
    const std::vector<vec3> scattered_reference = gi::subsurface_exitance(
        scattered, scattered_irradiance, scattered_sets, pool, error, gi::SubsurfaceBuild::scalar);
    for (gi::SubsurfaceBuild build : {gi::SubsurfaceBuild::avx2, gi::SubsurfaceBuild::avx512, gi::SubsurfaceBuild::best}) {
      CAPTURE(error);
      CAPTURE(static_cast<int>(build));
      const std::vector<vec3> out =
          gi::subsurface_exitance(square.samples, square.irradiance, square.sets, pool, error, build);
      CHECK(std::memcmp(out.data(), reference.data(), out.size() * sizeof(vec3)) == 0);
      const std::vector<vec3> scattered_out =
          gi::subsurface_exitance(scattered, scattered_irradiance, scattered_sets, pool, error, build);
      CHECK(std::memcmp(scattered_out.data(), scattered_reference.data(), scattered_out.size() * sizeof(vec3)) == 0);
    }
  }
}

TEST_CASE("Subsurface: the hierarchical gather is within its error of brute force") {
  const LitSquare square = lit_square(48);
  ThreadPool pool(2);
  const std::vector<vec3> brute = gi::subsurface_exitance(square.samples, square.irradiance, square.sets, pool, 0.0);
  const std::vector<vec3> fast = gi::subsurface_exitance(square.samples, square.irradiance, square.sets, pool);
  // Clusters were used (else this compares brute force with itself)
  CHECK(std::memcmp(brute.data(), fast.data(), brute.size() * sizeof(vec3)) != 0);
  const gi::IrradianceError error = gi::colour_error(brute, fast);
  const double rms = error.rms, worst = error.max;
  MESSAGE("RMS " << 100 * rms << " %, max " << 100 * worst << " %");
  // (Without the clusters' second-order term it is about 1 % RMS at this setting)
  CHECK(rms < 0.003);
  CHECK(worst < 0.015);
}

TEST_CASE("Subsurface: the hierarchical gather changes smoothly as a receiver moves (no popping)") {
  // An unlit probe (a receiver, not a source: the tree stays) moved in small steps across the
  // lit square; its error against brute force must be continuous: halving the step must about
  // halve the largest step-to-step change of the error, which a cluster that switched on or off
  // at a threshold (a jump of the same size at any step) would not.
  LitSquare square = lit_square(16);
  gi::Sample probe = square.samples[0];
  square.samples.push_back(probe);
  square.irradiance.push_back(uniform_irradiance(vec3(0.0f)));
  square.sets[0].samples.push_back(static_cast<std::uint32_t>(square.samples.size() - 1));
  ThreadPool pool(2);
  double largest = 0;
  auto largest_step = [&](int steps) {
    double previous = 0, out = 0;
    for (int step = 0; step <= steps; ++step) {
      square.samples.back().position = vec3(-0.5f + 2.0f * float(step) / float(steps), 0.37f, 0.0f);
      const float brute =
          gi::subsurface_exitance(square.samples, square.irradiance, square.sets, pool, 0.0).back().x;
      const float fast = gi::subsurface_exitance(square.samples, square.irradiance, square.sets, pool).back().x;
      const double error = double(fast) - double(brute);
      if (step > 0) out = std::max(out, std::fabs(error - previous));
      previous = error;
      largest = std::max(largest, std::fabs(error));
    }
    return out;
  };
  const double coarse = largest_step(200), fine = largest_step(400);
  MESSAGE("largest error " << largest << ", largest step " << coarse << " (200 steps), " << fine << " (400)");
  REQUIRE(largest > 0.0);
  CHECK(fine < 0.7 * coarse);
}

TEST_CASE("Subsurface: sources of zero area on one point (a cluster of radius 0) give finite light") {
  // Sixteen lit samples of zero area on one point form leaves of radius 0, which a receiver on
  // that point reaches at r = 0: the cluster's ramp must not be 0 / 0.
  LitSquare square = lit_square(12);
  for (int k = 0; k < 16; ++k) {
    gi::Sample s = square.samples[0];
    s.position = vec3(0.25f, 0.25f, 0.0f);
    s.area = 0.0f;
    square.samples.push_back(s);
    square.irradiance.push_back(uniform_irradiance(vec3(1.0f)));
    square.sets[0].samples.push_back(static_cast<std::uint32_t>(square.samples.size() - 1));
  }
  ThreadPool pool(1);
  const std::vector<vec3> m = gi::subsurface_exitance(square.samples, square.irradiance, square.sets, pool);
  for (std::size_t i = 0; i < m.size(); ++i) {
    CAPTURE(i);
    REQUIRE(std::isfinite(m[i].x));
    REQUIRE(std::isfinite(m[i].y));
    REQUIRE(std::isfinite(m[i].z));
  }
  CHECK(m.back().x > 0.0f);  // lit from the square around it
}

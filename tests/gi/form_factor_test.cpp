// Disk-to-point transfer (gi/form_factor.h) and the solver's use of it, against the exact form
// factor from a point to a coaxial disk facing it: F = R^2 / (r^2 + R^2) (e.g. Howell's catalogue
// of configuration factors, "differential element to parallel coaxial disk").
#include "gi/form_factor.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/thread_pool.h"
#include "gi/solver.h"
#include "gi_test_util.h"

namespace pbgi::gi {
namespace {
using namespace test;

double exact_coaxial(double r, double R) { return R * R / (r * r + R * R); }

// A receiver at the origin facing +z, unit-exitance emitters facing -z; returns E_n at the
// receiver after one iteration (direct light only).
double received_at_origin(std::vector<Sample> emitters, ThreadPool& pool) {
  Sample receiver;
  receiver.area = 1e-6f;
  std::vector<Sample> samples{receiver};
  for (Sample& e : emitters) {
    e.emission = vec3(1);
    set_frame(e, vec3(0, 0, -1));
    samples.push_back(e);
  }
  SolveOptions options;
  options.fixed_iterations = 1;
  return received_along_normal(solve(samples, options, pool).irradiance[0]).x;
}

TEST_CASE("Disk to point: one disk facing a point on its axis is exact") {
  ThreadPool pool(2);
  for (double ratio : {0.25, 0.5, 1.0, 2.0, 4.0, 10.0}) {
    const double R = 0.5, r = ratio * R;
    const float area = static_cast<float>(std::numbers::pi * R * R);
    CHECK(disk_to_point(area, 1.0f, float(r * r)) == approx_rel(exact_coaxial(r, R), 1e-6));
    Sample disk;
    disk.position = vec3(0, 0, float(r));
    disk.area = area;
    CHECK(received_at_origin({disk}, pool) == approx_rel(exact_coaxial(r, R), 1e-6));
  }
}

// The disk split into rings x sectors of small samples (each at its cell's mid-radius, with the
// cell's exact area). Two error sources, both shrinking with the cell size: each small sample's
// own disk term A/(pi d^2) in the denominator (d >= r, A = pi R^2 / cells), and the midpoint rule
// over each cell; both are second order in the cell size, so refining 4x in each direction must
// cut the error by ~16x (the test asks for 8x). Measured with 48 rings x 96 sectors: at most
// 1.7e-4 relative for r/R in [0.25, 4]; the test allows 5e-4.
double subdivided_disk(double r, double R, int rings, int sectors, ThreadPool& pool) {
  std::vector<Sample> cells;
  for (int ring = 0; ring < rings; ++ring) {
    const double r0 = R * ring / rings, r1 = R * (ring + 1) / rings, rm = 0.5 * (r0 + r1);
    for (int sector = 0; sector < sectors; ++sector) {
      const double phi = 2.0 * std::numbers::pi * (sector + 0.5) / sectors;
      Sample s;
      s.position = vec3(float(rm * std::cos(phi)), float(rm * std::sin(phi)), float(r));
      s.area = float(std::numbers::pi * (r1 * r1 - r0 * r0) / sectors);
      cells.push_back(s);
    }
  }
  return received_at_origin(cells, pool);
}

TEST_CASE("Disk to point: many small disks converge to the exact coaxial form factor") {
  ThreadPool pool(2);
  const double R = 1.0;
  for (double ratio : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    const double exact = exact_coaxial(ratio * R, R);
    const double coarse = subdivided_disk(ratio * R, R, 12, 24, pool);
    const double fine = subdivided_disk(ratio * R, R, 48, 96, pool);
    const double coarse_error = std::fabs(coarse / exact - 1), fine_error = std::fabs(fine / exact - 1);
    MESSAGE("r/R = " << ratio << ": exact " << exact << ", 12x24 cells " << coarse << " (rel. error "
                     << coarse_error << "), 48x96 cells " << fine << " (rel. error " << fine_error << ")");
    CHECK(fine_error < 5e-4);
    CHECK(fine_error < coarse_error / 8);
  }
}

}  // namespace
}  // namespace pbgi::gi

// subsurface_bench: time of the subsurface gather (gi/subsurface.h) over one translucent set of
// n samples, all lit, on 1 and 2 threads. The set is a unit square grid; the medium's cut-off
// (z_v + 20 / sigma_tr) covers the whole square, so every pair is evaluated (the worst case).
// Usage: subsurface_bench [ROUNDS]; prints the median of ROUNDS runs per row.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <vector>

#include "core/thread_pool.h"
#include "gi/subsurface.h"

using namespace pbgi;

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const gi::DipoleRgb medium = gi::make_dipole(scenes::Subsurface{vec3(0.5f, 2.0f, 8.0f), vec3(50.0f), 1.3f});
  std::printf("%8s %8s %12s %14s\n", "samples", "threads", "median_ms", "ns_per_pair");
  for (int side : {16, 32, 45, 64}) {
    const std::size_t n = static_cast<std::size_t>(side) * side;
    std::vector<gi::Sample> samples(n);
    std::vector<gi::SampleIrradiance> irradiance(n);
    for (std::size_t i = 0; i < n; ++i) {
      samples[i].position = vec3(float(i % side) / side, float(i / side) / side, 0.0f);
      samples[i].area = 1.0f / float(n);
      for (auto& ir : irradiance[i].ir) ir = vec3(1.0f);
    }
    std::vector<gi::TranslucentSet> sets = {{medium, std::vector<std::uint32_t>(n)}};
    std::iota(sets[0].samples.begin(), sets[0].samples.end(), 0u);
    for (unsigned threads : {1u, 2u}) {
      ThreadPool pool(threads);
      std::vector<double> ms;
      for (int r = 0; r < rounds; ++r) {
        const auto start = std::chrono::steady_clock::now();
        const std::vector<vec3> m = gi::subsurface_exitance(samples, irradiance, sets, pool);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        if (!(m[n / 2].x > 0.0f)) return 1;  // keep the work observable
      }
      std::sort(ms.begin(), ms.end());
      const double median = ms[ms.size() / 2];
      std::printf("%8zu %8u %12.2f %14.1f\n", n, threads, median, median * 1e6 / (double(n) * double(n)));
    }
  }
  return 0;
}

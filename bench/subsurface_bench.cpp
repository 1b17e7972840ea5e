// subsurface_bench: time of the subsurface gather (gi/subsurface.h) over one translucent set of
// n samples on 1 and 2 threads, brute force (error 0) against the hierarchy (the default error),
// and the hierarchy's error against brute force. The set is a unit square grid; the medium's
// cut-off (z_v + 20 / sigma_tr) covers the whole square, so brute force evaluates every pair
// (its worst case). The left half of the square is lit, the right half not, so that light
// diffuses across an edge; the lit half's irradiance varies smoothly.
// Usage: subsurface_bench [ROUNDS] [MAX_SIDE] [ERROR] [BUILD]; prints the median of ROUNDS runs
// per row. BUILD (best, avx512, avx2 or scalar: gi::SubsurfaceBuild) picks the profile's code,
// the same bits in each.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/irradiance_error.h"
#include "gi/subsurface.h"

using namespace pbgi;

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const int max_side = argc > 2 ? std::atoi(argv[2]) : 128;
  const double error = argc > 3 ? std::atof(argv[3]) : gi::kSubsurfaceError;
  const std::string build_name = argc > 4 ? argv[4] : "best";
  const gi::SubsurfaceBuild build = build_name == "avx512" ? gi::SubsurfaceBuild::avx512
                                    : build_name == "avx2"   ? gi::SubsurfaceBuild::avx2
                                    : build_name == "scalar" ? gi::SubsurfaceBuild::scalar
                                                             : gi::SubsurfaceBuild::best;
  const gi::DipoleRgb medium = gi::make_dipole(scenes::Subsurface{vec3(0.5f, 2.0f, 8.0f), vec3(50.0f), 1.3f});
  std::printf("%8s %8s %13s %13s %9s %10s %10s\n", "samples", "threads", "brute_ms", "hierarchy_ms", "speed-up",
              "rms_error", "max_error");
  for (int side : {16, 32, 64, 128, 256}) {
    if (side > max_side) break;
    const std::size_t n = static_cast<std::size_t>(side) * side;
    std::vector<gi::Sample> samples(n);
    std::vector<gi::SampleIrradiance> irradiance(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float x = float(i % side) / side, y = float(i / side) / side;
      samples[i].position = vec3(x, y, 0.0f);
      samples[i].area = 1.0f / float(n);
      const vec3 e = x < 0.5f ? vec3(1.0f + 0.5f * std::sin(7.0f * y), 1.0f, 0.5f + y) : vec3(0.0f);
      for (auto& ir : irradiance[i].ir) ir = e;
    }
    std::vector<gi::TranslucentSet> sets = {{medium, std::vector<std::uint32_t>(n)}};
    std::iota(sets[0].samples.begin(), sets[0].samples.end(), 0u);
    const bool brute = n <= 16384;  // (above, brute force takes minutes)
    std::vector<vec3> reference, hierarchical;
    for (unsigned threads : {1u, 2u}) {
      ThreadPool pool(threads);
      auto time = [&](double error, std::vector<vec3>& out) {
        std::vector<double> ms;
        for (int r = 0; r < rounds; ++r) {
          const auto start = std::chrono::steady_clock::now();
          out = gi::subsurface_exitance(samples, irradiance, sets, pool, error, build);
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        }
        std::sort(ms.begin(), ms.end());
        return ms[ms.size() / 2];
      };
      const double brute_ms = brute ? time(0.0, reference) : 0.0;
      const double hierarchy_ms = time(error, hierarchical);
      // Errors per sample and channel relative to the channel's mean exitance
      const gi::IrradianceError measured = brute ? gi::colour_error(reference, hierarchical) : gi::IrradianceError{};
      const double rms = measured.rms, worst = measured.max;
      if (brute)
        std::printf("%8zu %8u %13.2f %13.2f %8.1fx %9.3f%% %9.3f%%\n", n, threads, brute_ms, hierarchy_ms,
                    brute_ms / hierarchy_ms, 100 * rms, 100 * worst);
      else
        std::printf("%8zu %8u %13s %13.2f %9s %10s %10s\n", n, threads, "-", hierarchy_ms, "-", "-", "-");
    }
  }
  return 0;
}

// How far one solution is from a reference, as the benchmarks and tests report it: the error of
// the irradiance along each sample's normal, per colour channel, relative to the reference's
// mean: e = |E_approx - E_ref| / mean over samples and channels of |E_ref|. RMS and max of e
// over the first `count` samples (e.g. the surface samples, without the punctual lights').
// The same metric as bench/hierarchy_bench.cpp. For measurements only: not on the pixel path.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "gi/solver.h"

namespace pbgi::gi {

struct IrradianceError {
  double rms = 0, max = 0;
};

inline IrradianceError irradiance_error(std::span<const SampleIrradiance> reference,
                                        std::span<const SampleIrradiance> approx, std::size_t count) {
  double mean = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const vec3 e = received_along_normal(reference[i]);
    mean += (std::fabs(e.x) + std::fabs(e.y) + std::fabs(e.z)) / 3.0;
  }
  mean = std::max(mean / static_cast<double>(std::max<std::size_t>(count, 1)), 1e-30);
  IrradianceError out;
  for (std::size_t i = 0; i < count; ++i) {
    const vec3 d = received_along_normal(approx[i]) - received_along_normal(reference[i]);
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(d[c]) / mean;
      out.rms += e * e;
      out.max = std::max(out.max, e);
    }
  }
  out.rms = std::sqrt(out.rms / (3.0 * static_cast<double>(std::max<std::size_t>(count, 1))));
  return out;
}

// The same for per-sample colours (the subsurface exitance, gi/subsurface.h), each channel
// relative to that channel's mean over the reference: e = (approx - ref) / mean_c(ref).
inline IrradianceError colour_error(std::span<const vec3> reference, std::span<const vec3> approx) {
  dvec3 mean(0.0);
  for (const vec3& m : reference) mean += dvec3(m);
  mean /= static_cast<double>(std::max<std::size_t>(reference.size(), 1));
  IrradianceError out;
  for (std::size_t i = 0; i < reference.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double e = (double(approx[i][c]) - double(reference[i][c])) / mean[c];
      out.rms += e * e;
      out.max = std::max(out.max, std::fabs(e));
    }
  out.rms = std::sqrt(out.rms / double(3 * std::max<std::size_t>(reference.size(), 1)));
  return out;
}

}  // namespace pbgi::gi

#include "gi/subsurface.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>

#include "core/detmath.h"

namespace pbgi::gi {
namespace {

constexpr std::size_t kReceiversPerTask = 32;
constexpr double kCutoffExponent = 20.0;

// A source sample as the gather reads it.
struct Source {
  dvec3 position;
  double radius;  // of the disk of area A_j
  dvec3 irradiance;
};

double cutoff_distance(const DipoleRgb& medium) {
  double r = 0;
  for (const Dipole& d : medium.channel) {
    if (!(d.sigma_tr > 0)) return std::numeric_limits<double>::infinity();
    r = std::max(r, d.z_v + kCutoffExponent / d.sigma_tr);
  }
  return r;
}

}  // namespace

std::vector<TranslucentSet> translucent_sets(const scenes::Scene& scene, const SampledScene& sampled) {
  std::vector<TranslucentSet> sets;
  std::vector<std::size_t> set_of_material(scene.materials.size(), SIZE_MAX);
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    const std::uint32_t material = sampled.primitives[p].material;
    if (!scene.materials[material].subsurface) continue;
    if (set_of_material[material] == SIZE_MAX) {
      set_of_material[material] = sets.size();
      sets.push_back({make_dipole(*scene.materials[material].subsurface), {}, material});
    }
    std::vector<std::uint32_t>& members = sets[set_of_material[material]].samples;
    const auto vertices = static_cast<std::uint32_t>(sampled.primitives[p].positions.size());
    for (std::uint32_t v = 0; v < vertices; ++v) members.push_back(sampled.first_sample[p] + v);
    if (sampled.back_first_sample[p] != kNoBackSamples)
      for (std::uint32_t v = 0; v < vertices; ++v) members.push_back(sampled.back_first_sample[p] + v);
  }
  return sets;
}

std::vector<vec3> subsurface_exitance(std::span<const Sample> samples, std::span<const SampleIrradiance> irradiance,
                                      std::span<const TranslucentSet> sets, ThreadPool& pool) {
  std::vector<vec3> exitance(samples.size(), vec3(0.0f));
  // Gather each set's lit sources, in set order.
  std::vector<std::vector<Source>> sources(sets.size());
  struct Task {
    std::size_t set, begin, end;
  };
  std::vector<Task> tasks;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    for (std::uint32_t j : sets[s].samples) {
      const vec3 e = glm::max(received_along_normal(irradiance[j]), vec3(0.0f));
      if (e == vec3(0.0f)) continue;  // adds exactly 0
      sources[s].push_back({dvec3(samples[j].position), std::sqrt(double(samples[j].area) / detmath::kPi), dvec3(e)});
    }
    for (std::size_t b = 0; b < sets[s].samples.size(); b += kReceiversPerTask)
      tasks.push_back({s, b, std::min(b + kReceiversPerTask, sets[s].samples.size())});
  }
  // Each receiver sums the dipole-weighted irradiance of its set's sources.
  pool.parallel_for(tasks.size(), [&](std::size_t t, unsigned) {
    const Task& task = tasks[t];
    const TranslucentSet& set = sets[task.set];
    const double cutoff = cutoff_distance(set.medium);
    for (std::size_t k = task.begin; k < task.end; ++k) {
      const std::uint32_t i = set.samples[k];
      const dvec3 x = dvec3(samples[i].position);
      dvec3 sum(0.0);
      for (const Source& src : sources[task.set]) {
        const double r = glm::length(x - src.position);
        if (r > cutoff) continue;
        for (int c = 0; c < 3; ++c)
          sum[c] += src.irradiance[c] * dipole_disk_integral(set.medium.channel[c], r, src.radius);
      }
      exitance[i] = vec3(sum);
    }
  });
  return exitance;
}

}  // namespace pbgi::gi

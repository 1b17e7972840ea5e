#include "cli/reference_frame.h"

#include <cstdio>

#include "reference/progress.h"

namespace pbgi::cli {

namespace {
int samples_per_pixel(const Options& options) { return options.spp > 0 ? options.spp : kDefaultSpp; }
}  // namespace

ReferenceFrame render_reference(const Options& options, const scenes::Scene& scene, const scenes::Camera& camera,
                                ThreadPool& pool, bool show_progress) {
  reference::PathTraceSettings settings;
  settings.width = options.width;
  settings.height = options.height;
  settings.samples_per_pixel = samples_per_pixel(options);
  settings.exposure = options.exposure;
  settings.light_only = options.view == View::Irradiance;
  reference::ProgressLine line(options.width, settings.samples_per_pixel, !show_progress);
  ReferenceFrame frame;
  frame.image = reference::path_trace(scene, camera, settings, pool, &frame.stats,
                                      [&](std::size_t done, std::size_t rows, std::uint64_t rays, double seconds) {
                                        line.update(done, rows, rays, seconds);
                                      });
  line.finish();
  return frame;
}

std::string reference_summary(const Options& options, const std::string& source, const ReferenceFrame& frame,
                              unsigned threads) {
  const reference::PathTraceStats& s = frame.stats;
  const double samples = static_cast<double>(options.width) * options.height * samples_per_pixel(options);
  char line[2048];
  std::snprintf(line, sizeof line,
                "pbgi: %s -> %s %dx%d threads=%u reference=pathtrace spp=%d emissive_triangles=%zu rays=%llu "
                "Mrays/s=%.2f Msamples/s=%.3f bvh=%.3fs trace=%.3fs\n",
                source.c_str(), options.output.c_str(), options.width, options.height, threads, samples_per_pixel(options),
                s.emissive_triangles, static_cast<unsigned long long>(s.rays),
                s.trace_seconds > 0 ? static_cast<double>(s.rays) / s.trace_seconds * 1e-6 : 0.0,
                s.trace_seconds > 0 ? samples / s.trace_seconds * 1e-6 : 0.0, s.build_seconds, s.trace_seconds);
  return line;
}

}  // namespace pbgi::cli

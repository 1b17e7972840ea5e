// --reference pathtrace: a frame path-traced (reference/path_tracer.h) instead of rendered with
// PBGI, from the same posed scene and camera, with the progress line and its summary figures.
#pragma once

#include <string>

#include "cli/options.h"
#include "core/image.h"
#include "core/thread_pool.h"
#include "reference/path_tracer.h"
#include "scenes/scene.h"

namespace pbgi::cli {

struct ReferenceFrame {
  Image image;
  reference::PathTraceStats stats;
};

ReferenceFrame render_reference(const Options& options, const scenes::Scene& scene, const scenes::Camera& camera,
                                ThreadPool& pool, bool show_progress);

// The still's last stderr line: "pbgi: SOURCE -> OUTPUT WxH threads=.. spp=.. rays=.. Mrays/s=.. ...".
std::string reference_summary(const Options& options, const std::string& source, const ReferenceFrame& frame,
                              unsigned threads);

}  // namespace pbgi::cli

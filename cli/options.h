// The command line of `pbgi` (see usage_text() and docs/command-line.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pbgi::cli {

inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 8192LL * 8192LL;
inline constexpr int kDefaultSpp = 64;     // --spp
inline constexpr int kMaxSpp = 1 << 20;

// --view: what the image shows.
enum class View {
  Shaded,   // the scene as lit by PBGI (shading/renderer.h)
  Samples,  // the sample disks coloured by the irradiance they received (shading/sample_view.h)
  Irradiance,  // the scene in white diffuse, light only (RenderSettings::light_only)
};

struct Options {
  std::string scene;                // empty: the embedded default scene
  std::string output = "render.png";
  std::string scene_selector;       // --scene: a glTF scene by index or name
  std::string camera_selector;      // --camera: a camera by index or name
  std::string animation_selector;   // --animation: by index or name, or "none"
  float time = 0.0f;                // --time, seconds (single frames)
  bool sequence = false;            // --frames given
  int first_frame = 0, last_frame = 0;
  float fps = 24.0f;
  bool quiet = false;
  std::string stats_json;           // --stats-json: per-frame statistics as JSON lines
  int width = 512;
  int height = 512;
  unsigned threads = 0;             // 0: one per hardware thread
  int iterations = 0;               // 0: iterate until converged
  int max_iterations = 200;
  float tolerance = 1e-4f;
  float damping = 1.0f;
  std::string solver = "auto";      // --solver auto|hierarchy|brute
  std::string row_sum_bound = "diverging";  // --row-sum-bound always|never|diverging
  float hierarchy_error = -1.0f;    // --hierarchy-error; < 0: gi::HierarchyOptions' default
  std::size_t samples = 4096;
  float exposure = 1.0f;
  View view = View::Shaded;
  std::string iteration_images;     // --iteration-images: a pattern for the image after each iteration
  // OBJ subdivision cages (scenes/subdivision/cage_scene.h):
  std::string subdiv_scheme;        // --subdiv-scheme: catmark, loop or bilinear; empty: the file's
  int subdiv_rate = 0;              // --subdiv-rate: segments per cage edge; 0: adaptive
  float subdiv_pixels = 4.0f;       // --subdiv-pixels: adaptive target segment length on screen
  bool use_groups = true;           // --no-groups: ignore the scene's group dependencies
  // --coherence (shading/frame_coherence.h): -1 off (every frame cold), 0 warm (converge from the
  // last frame), N > 0 exactly N iterations per frame from the last frame.
  int coherence = -1;
  // --keyframe-interval: with --coherence, frames whose number is a multiple of it are solved
  // cold (a fresh coherence state); 0: only the run's first frame.
  int keyframe_interval = 0;
  float proxy_ratio = 0.0f;         // --proxy-ratio; 0: off (shading::RenderSettings::proxy_ratio)
  bool per_pixel = true;            // --no-per-pixel: vertex GI on flagged materials too
  bool area_light = false;          // --area-light: scenes::add_area_light
  std::uint64_t max_memory = 0;     // --max-memory, bytes; 0: memory::default_budget()
  // --transfer visibility (reference/visibility_transfer.h): the solve's disks exchange light
  // through ray-cast visibility instead of negative light.
  bool visibility_transfer = false;
  // --reference pathtrace (reference/path_tracer.h): the image path-traced instead of PBGI.
  bool path_trace = false;
  int spp = 0;                      // --spp: path samples per pixel; 0: kDefaultSpp
  bool help = false;
  std::string batch;                // --batch: a file of jobs, one command line each (cli/batch.h)
};

// Throws InputError with a one-line message for an unknown option, a missing or malformed value,
// or a value out of range (e.g. "--width 0: must be an integer from 1 to 16384").
Options parse_options(int argc, const char* const* argv);

std::string usage_text();

}  // namespace pbgi::cli

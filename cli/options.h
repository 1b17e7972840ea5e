// The command line of `pbgi` (see usage_text() and the README).
#pragma once

#include <cstddef>
#include <string>

namespace pbgi::cli {

inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 8192LL * 8192LL;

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
  std::size_t samples = 4096;
  float exposure = 1.0f;
  bool use_groups = true;           // --no-groups: ignore the scene's group dependencies
  bool help = false;
};

// Throws InputError with a one-line message for an unknown option, a missing or malformed value,
// or a value out of range (e.g. "--width 0: must be an integer from 1 to 16384").
Options parse_options(int argc, const char* const* argv);

std::string usage_text();

}  // namespace pbgi::cli

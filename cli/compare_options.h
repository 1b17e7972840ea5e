// The command line of `pbgi compare A B [options]` (compare_usage_text(), docs/compare.md).
#pragma once

#include <string>
#include <vector>

#include "core/image_compare.h"

namespace pbgi::cli {

// Exit statuses, idiff's (OpenImageIO): 0 pass, 1 warning, 2 failure, 3 the images have different
// sizes, 4 a file or option error (nothing compared).
enum CompareStatus { kComparePass = 0, kCompareWarn = 1, kCompareFail = 2, kCompareSizeMismatch = 3, kCompareError = 4 };

// A warn and a fail threshold on one figure; a negative threshold is not checked.
struct Thresholds {
  double warn = -1.0, fail = -1.0;
};

struct CompareOptions {
  std::string a, b;                  // the image under test, the reference
  std::vector<PixelRect> exclude;    // --exclude, in the order given
  bool mask_emitters = false;        // --mask-emitters
  float emitter_threshold = 1.0f;    // --emitter-threshold
  int block = 16;                    // --block: worst regions' side in pixels
  int worst = 5;                     // --worst: how many blocks are listed
  std::string error_image;           // --error-image FILE.png
  float error_scale = 1.0f;          // --error-scale: the relative error shown red
  Thresholds l2;                     // --warn-l2, --fail-l2: relative L2
  Thresholds matched_l2;             // --warn-matched-l2, --fail-matched-l2
  Thresholds mean;                   // --warn-mean, --fail-mean: |mean ratio - 1|
  bool json = false;                 // --json: one JSON object on stdout instead of the report
  bool help = false;
};

// argv[0] is "compare". Throws InputError with one line for an unknown option, a bad value or a
// missing image.
CompareOptions parse_compare_options(int argc, const char* const* argv);

std::string compare_usage_text();

}  // namespace pbgi::cli

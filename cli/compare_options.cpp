#include "cli/compare_options.h"

#include <charconv>

#include "cli/parse_number.h"
#include "core/error.h"

namespace pbgi::cli {
namespace {

// "X0,Y0,X1,Y1": four non-negative integers with X0 < X1 and Y0 < Y1.
PixelRect parse_rect(const std::string& option, const std::string& text) {
  int v[4] = {};
  const char* p = text.data();
  const char* end = p + text.size();
  bool ok = !text.empty();
  for (int k = 0; k < 4 && ok; ++k) {
    auto [next, ec] = std::from_chars(p, end, v[k]);
    ok = ec == std::errc() && v[k] >= 0 && (k < 3 ? next != end && *next == ',' : next == end);
    p = next + 1;
  }
  if (!ok || v[0] >= v[2] || v[1] >= v[3])
    throw InputError(option + " " + (text.empty() ? "''" : text) +
                     ": must be X0,Y0,X1,Y1, the pixels [X0,X1) x [Y0,Y1), with 0 <= X0 < X1 and 0 <= Y0 < Y1");
  return {v[0], v[1], v[2], v[3]};
}

}  // namespace

std::string compare_usage_text() {
  return "usage: pbgi compare A B [options]\n"
         "Compares image A with the reference image B and prints how far A is from B: the mean ratio,\n"
         "the relative L2 error, the exposure-matched relative L2 error and the worst blocks.\n"
         "A and B are linear .exr files or .png files (decoded from sRGB to linear), of one size.\n"
         "\n"
         "  --exclude X0,Y0,X1,Y1  leave the pixels [X0,X1) x [Y0,Y1) out of every figure (repeatable)\n"
         "  --mask-emitters       leave out every pixel with a channel above --emitter-threshold in A or\n"
         "                        in B, and the 8 pixels around it (e.g. a visible light)\n"
         "  --emitter-threshold T the radiance --mask-emitters treats as an emitter [1]\n"
         "  --block N             side of the blocks ranked as worst regions, in pixels [16]\n"
         "  --worst N             how many of the worst blocks to list, 0..1000 [5]\n"
         "  --error-image FILE.png  write the relative error per pixel in false colour: black 0, blue\n"
         "                        0.25, green 0.5, yellow 0.75, red 1 (times --error-scale), white\n"
         "                        above, grey left out\n"
         "  --error-scale X       the relative error shown red in --error-image [1]\n"
         "  --warn-l2 X, --fail-l2 X  warn, fail when the relative L2 error is above X\n"
         "  --warn-matched-l2 X, --fail-matched-l2 X  the same for the exposure-matched one\n"
         "  --warn-mean X, --fail-mean X  the same for |mean ratio - 1|\n"
         "  --json                print one JSON object instead of the report\n"
         "  -h, --help            show this help\n"
         "\n"
         "Exit status, as idiff's: 0 pass, 1 a warning threshold exceeded, 2 a failure threshold\n"
         "exceeded, 3 the images differ in size, 4 an image cannot be read, a bad option, or nothing\n"
         "to compare. Without thresholds the comparison passes. See docs/compare.md.\n";
}

CompareOptions parse_compare_options(int argc, const char* const* argv) {
  CompareOptions o;
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(arg + ": needs a value (see pbgi compare --help)");
      return argv[++i];
    };
    auto threshold = [&] { return parse_number<double>(arg, value(), 0.0, 1e9); };
    if (arg == "-h" || arg == "--help") o.help = true;
    else if (arg == "--exclude") o.exclude.push_back(parse_rect(arg, value()));
    else if (arg == "--mask-emitters") o.mask_emitters = true;
    else if (arg == "--emitter-threshold") o.emitter_threshold = parse_number<float>(arg, value(), 0.0f, 1e9f);
    else if (arg == "--block") o.block = parse_number<int>(arg, value(), 1, 16384);
    else if (arg == "--worst") o.worst = parse_number<int>(arg, value(), 0, 1000);
    else if (arg == "--error-image") {
      o.error_image = value();
      const std::string ext = o.error_image.size() >= 4 ? o.error_image.substr(o.error_image.size() - 4) : "";
      if (ext != ".png" && ext != ".PNG") throw InputError(o.error_image + ": --error-image writes a .png file");
    }
    else if (arg == "--error-scale") o.error_scale = parse_number<float>(arg, value(), 1e-6f, 1e6f);
    else if (arg == "--warn-l2") o.l2.warn = threshold();
    else if (arg == "--fail-l2") o.l2.fail = threshold();
    else if (arg == "--warn-matched-l2") o.matched_l2.warn = threshold();
    else if (arg == "--fail-matched-l2") o.matched_l2.fail = threshold();
    else if (arg == "--warn-mean") o.mean.warn = threshold();
    else if (arg == "--fail-mean") o.mean.fail = threshold();
    else if (arg == "--json") o.json = true;
    else if (arg.size() > 1 && arg[0] == '-') throw InputError(arg + ": unknown option (see pbgi compare --help)");
    else images.push_back(arg);
  }
  if (o.help) return o;
  if (images.size() != 2)
    throw InputError("compare: needs two images, A and the reference B (got " + std::to_string(images.size()) +
                     "; see pbgi compare --help)");
  o.a = images[0];
  o.b = images[1];
  return o;
}

}  // namespace pbgi::cli

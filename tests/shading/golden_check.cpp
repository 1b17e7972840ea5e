// golden_check: renders one golden scene and compares its decoded 8-bit pixels exactly with
// golden/<name>.png. One test per line of golden/manifest.txt (tests/shading/CMakeLists.txt).
//
// On a mismatch it writes <out-dir>/<name>.actual.png, .expected.png and .diff.png (the absolute
// difference amplified x16), prints how many pixels differ, the largest difference and the first
// differing pixel, and exits 1. With PBGI_UPDATE_GOLDENS=1 in the environment it writes the
// golden instead (`cmake --build build --target update-goldens` does that for every golden).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/image_io.h"
#include "tests/golden_scene.h"

using namespace pbgi;

namespace {

struct Args {
  std::string name, source_dir, golden_dir, out_dir;
  unsigned threads = 2;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    std::string k = argv[i], v = argv[i + 1];
    if (k == "--name") a.name = v;
    else if (k == "--source-dir") a.source_dir = v;
    else if (k == "--out-dir") a.out_dir = v;
    else if (k == "--threads") a.threads = static_cast<unsigned>(std::stoul(v));
    else throw InputError("golden_check: unknown argument " + k);
  }
  if (a.name.empty() || a.source_dir.empty() || a.out_dir.empty())
    throw InputError("golden_check: needs --name, --source-dir and --out-dir");
  a.golden_dir = a.source_dir + "/golden";
  return a;
}

Image8 render_golden(const Args& a) {
  for (const auto& g : testing::read_golden_manifest(a.source_dir))
    if (g.name == a.name) return to_srgb8(testing::render_golden_scene(g, a.threads));
  throw InputError("golden_check: no scene named " + a.name + " in golden/manifest.txt");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Args a = parse(argc, argv);
    Image8 actual = render_golden(a);
    std::string golden = a.golden_dir + "/" + a.name + ".png";
    const char* update = std::getenv("PBGI_UPDATE_GOLDENS");
    if (update && std::string(update) == "1") {
      write_png8(golden, actual);
      std::printf("golden %s: updated %s\n", a.name.c_str(), golden.c_str());
      return 0;
    }
    Image8 expected = read_png8(golden);
    if (expected.width != actual.width || expected.height != actual.height) {
      std::printf("golden %s: size %dx%d differs from the golden's %dx%d\n", a.name.c_str(), actual.width,
                  actual.height, expected.width, expected.height);
      return 1;
    }
    Image8 diff = actual;
    long differing = 0;
    int largest = 0, first_x = -1, first_y = -1;
    for (int y = 0; y < actual.height; ++y)
      for (int x = 0; x < actual.width; ++x) {
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
          std::size_t i = (static_cast<std::size_t>(y) * actual.width + x) * 3 + c;
          int d = std::abs(static_cast<int>(actual.rgb[i]) - static_cast<int>(expected.rgb[i]));
          diff.rgb[i] = static_cast<std::uint8_t>(std::min(255, d * 16));
          largest = std::max(largest, d);
          differs |= d != 0;
        }
        if (differs && differing++ == 0) first_x = x, first_y = y;
      }
    if (differing == 0) {
      std::printf("golden %s: %dx%d identical to %s\n", a.name.c_str(), actual.width, actual.height, golden.c_str());
      return 0;
    }
    std::filesystem::create_directories(a.out_dir);
    std::string base = a.out_dir + "/" + a.name;
    write_png8(base + ".actual.png", actual);
    write_png8(base + ".expected.png", expected);
    write_png8(base + ".diff.png", diff);
    std::printf("golden %s: %ld pixels differ (largest difference %d/255, first at x=%d y=%d); wrote %s.{actual,expected,diff}.png\n"
                "  if the change is intended, regenerate with: cmake --build build --target update-goldens\n",
                a.name.c_str(), differing, largest, first_x, first_y, base.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::printf("golden_check: error: %s\n", e.what());
    return 1;
  }
}

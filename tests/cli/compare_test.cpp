// `pbgi compare` run as a CI user runs it: exit statuses for pass, warning, failure, a size
// mismatch and unreadable input; the report, the JSON, the error image.
#include <doctest/doctest.h>

#include <array>
#include <set>
#include <string>

#include "core/image_io.h"
#include "tests/cli/program_run.h"

namespace fs = std::filesystem;
using namespace pbgi::test;  // NOLINT: the helpers of tests/cli/program_run.h

namespace {

// A lit 64 x 48 image with a gradient, so no two blocks are alike.
pbgi::Image reference(int w = 64, int h = 48) {
  pbgi::Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.at(x, y) = pbgi::vec3(0.2f + 0.005f * x, 0.3f + 0.004f * y, 0.25f);
  return im;
}

pbgi::Image scaled(pbgi::Image im, float s) {
  for (auto& p : im.pixels) p *= s;
  return im;
}

// b.exr the reference, and the given image as a.exr, in a fresh folder.
fs::path folder_with(const std::string& name, const pbgi::Image& a) {
  const fs::path dir = scratch("compare_" + name);
  pbgi::write_image((dir / "b.exr").string(), reference());
  pbgi::write_image((dir / "a.exr").string(), a);
  return dir;
}

}  // namespace

TEST_CASE("pbgi compare: identical images pass with every figure at its ideal") {
  const fs::path dir = folder_with("identical", reference());
  const Run r = run("compare a.exr b.exr --fail-l2 0 --fail-mean 0 --fail-matched-l2 0", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.find("mean ratio A/B                 1.0000") != std::string::npos);
  CHECK(r.out.find("relative L2 |A-B|/|B|          0.0000") != std::string::npos);
  CHECK(r.out.find("3072 of 3072 pixels compared") != std::string::npos);
  CHECK(r.out.rfind("PASS\n") == r.out.size() - 5);
}

TEST_CASE("pbgi compare: thresholds give idiff's statuses, 0 pass, 1 warning, 2 failure") {
  // 3 % brighter: relative L2 0.03, |mean ratio - 1| 0.03, exposure-matched 0.
  const fs::path dir = folder_with("thresholds", scaled(reference(), 1.03f));
  CHECK(run("compare a.exr b.exr", dir).exit_code == 0);  // no thresholds: pass
  CHECK(run("compare a.exr b.exr --warn-l2 0.05 --fail-l2 0.1", dir).exit_code == 0);
  const Run warn = run("compare a.exr b.exr --warn-l2 0.02 --fail-l2 0.1", dir);
  CHECK(warn.exit_code == 1);
  CHECK(warn.out.find("WARNING: relative L2 0.03 > --warn-l2 0.02") != std::string::npos);
  const Run fail = run("compare a.exr b.exr --warn-mean 0.01 --fail-mean 0.02 --warn-l2 0.02", dir);
  CHECK(fail.exit_code == 2);
  CHECK(fail.out.find("FAILURE: |mean ratio - 1| 0.03 > --fail-mean 0.02; relative L2 0.03 > --warn-l2 0.02") !=
        std::string::npos);
  // An exposure difference alone passes the exposure-matched threshold.
  const Run matched = run("compare a.exr b.exr --fail-matched-l2 1e-6", dir);
  CHECK(matched.exit_code == 0);
  CHECK(matched.out.find("(A scaled by s = 0.9709)") != std::string::npos);
}

TEST_CASE("pbgi compare: the worst block is where the difference is, and --exclude removes it") {
  pbgi::Image a = reference();
  for (int y = 20; y < 24; ++y)
    for (int x = 40; x < 44; ++x) a.at(x, y) *= 1.5f;  // inside block x 32-48, y 16-32
  const fs::path dir = folder_with("worst", a);
  const Run r = run("compare a.exr b.exr --worst 2", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("     1  ") != std::string::npos);
  CHECK(r.out.find("x 32-48  y 16-32") != std::string::npos);
  const Run excluded = run("compare a.exr b.exr --exclude 40,20,44,24 --fail-l2 0", dir);
  CHECK(excluded.exit_code == 0);
  CHECK(excluded.out.find("3056 of 3072 pixels compared") != std::string::npos);
}

TEST_CASE("pbgi compare: --mask-emitters leaves out a light that differs, with its neighbours") {
  pbgi::Image b = reference();
  pbgi::Image a = reference();
  b.at(10, 10) = pbgi::vec3(17.0f, 12.0f, 4.0f);
  a.at(10, 10) = pbgi::vec3(8.0f, 6.0f, 2.0f);
  const fs::path dir = scratch("compare_emitters");
  pbgi::write_image((dir / "b.exr").string(), b);
  pbgi::write_image((dir / "a.exr").string(), a);
  CHECK(run("compare a.exr b.exr --fail-l2 0.01", dir).exit_code == 2);
  const Run masked = run("compare a.exr b.exr --fail-l2 0 --mask-emitters", dir);
  CHECK(masked.exit_code == 0);
  CHECK(masked.out.find("3063 of 3072 pixels compared") != std::string::npos);
}

TEST_CASE("pbgi compare: --json is one object with the figures and the status") {
  const fs::path dir = folder_with("json", scaled(reference(), 2.0f));
  const Run r = run("compare a.exr b.exr --json --fail-mean 0.5 --worst 1", dir);
  CHECK(r.exit_code == 2);
  CHECK(lines(r.out) == 1);
  CHECK(r.out.front() == '{');
  CHECK(r.out.find("\"mean_ratio\":2,") != std::string::npos);
  CHECK(r.out.find("\"relative_l2\":1,") != std::string::npos);
  CHECK(r.out.find("\"exposure_scale\":0.5,") != std::string::npos);
  CHECK(r.out.find("\"status\":\"fail\",\"exit_code\":2") != std::string::npos);
  CHECK(r.out.find("\"worst\":[{\"x0\":0,\"y0\":0,\"x1\":16,\"y1\":16,") != std::string::npos);
}

TEST_CASE("pbgi compare: a PNG is decoded from sRGB to linear before it is compared") {
  const fs::path dir = folder_with("png", reference());
  pbgi::write_image((dir / "a.png").string(), reference());  // 8-bit sRGB: quantised, same level
  const Run r = run("compare a.png b.exr --fail-l2 0.01 --fail-mean 0.005", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("relative L2 |A-B|/|B|          0.0000") == std::string::npos);  // not bit-exact
}

TEST_CASE("pbgi compare: --error-image writes the false-colour error, not all one colour") {
  pbgi::Image a = reference();
  for (int x = 0; x < 32; ++x) a.at(x, 5) *= 1.4f;  // a 40 % error along part of one row
  const fs::path dir = folder_with("error_image", a);
  const Run r = run("compare a.exr b.exr --error-image err.png --error-scale 0.8 --exclude 60,40,64,48", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("error image err.png: relative error per pixel, black 0, blue 0.2, green 0.4, yellow 0.6, red 0.8") !=
        std::string::npos);
  const pbgi::Image8 e = pbgi::read_png8((dir / "err.png").string());
  REQUIRE(e.width == 64);
  REQUIRE(e.height == 48);
  std::set<std::array<std::uint8_t, 3>> colours;
  for (std::size_t i = 0; i < e.rgb.size(); i += 3) colours.insert({e.rgb[i], e.rgb[i + 1], e.rgb[i + 2]});
  CHECK(colours.size() == 3u);  // black (no error), the 40 % error's green, grey (left out)
  CHECK(colours.count({0, 0, 0}) == 1);
  CHECK(colours.count({0, 255, 0}) == 1);  // 0.4 / 0.8 = the middle stop
  CHECK(colours.count({128, 128, 128}) == 1);
  const std::size_t on_row = (5 * 64 + 3) * 3;
  CHECK(e.rgb[on_row + 1] == 255);
}

TEST_CASE("pbgi compare: images of different sizes are status 3, with one line naming both files") {
  const fs::path dir = scratch("compare_sizes");
  pbgi::write_image((dir / "b.exr").string(), reference());
  pbgi::write_image((dir / "a.exr").string(), reference(32, 48));
  const Run r = run("compare a.exr b.exr --error-image err.png", dir);
  CHECK(r.exit_code == 3);
  CHECK(r.out.empty());
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("pbgi compare: error: a.exr is 32x48 but b.exr is 64x48") == 0);
  CHECK(!fs::exists(dir / "err.png"));
}

TEST_CASE("pbgi compare: an unreadable image, a wrong format or a bad option is status 4 and one line") {
  const fs::path dir = folder_with("bad", reference());
  { std::ofstream(dir / "broken.exr") << "not an image"; }
  { std::ofstream(dir / "earlier.png") << "earlier"; }
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {Case{"compare a.exr missing.exr", "missing.exr: "},
                        Case{"compare broken.exr b.exr", "broken.exr: "},
                        Case{"compare a.exr b.tif", "b.tif: cannot read '.tif' images"},
                        Case{"compare a.exr", "compare: needs two images"},
                        Case{"compare a.exr b.exr --fail-l2 -1", "--fail-l2 -1: must be a number"},
                        Case{"compare a.exr b.exr --exclude 1,2,3", "--exclude 1,2,3: must be X0,Y0,X1,Y1"},
                        Case{"compare a.exr b.exr --exclude 100,0,120,5", "--exclude 100,0,120,5: outside the 64x48"},
                        Case{"compare a.exr b.exr --error-image e.exr", "e.exr: --error-image writes a .png"},
                        Case{"compare a.exr b.exr --frobnicate", "--frobnicate: unknown option"},
                        Case{"compare broken.exr b.exr --error-image earlier.png", "broken.exr: "}}) {
    CAPTURE(c.args);
    const Run r = run(c.args, dir);
    CHECK(r.exit_code == 4);
    CHECK(r.out.empty());
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("pbgi compare: error: " + c.expected) == 0);
  }
  CHECK(slurp(dir / "earlier.png") == "earlier");
}

TEST_CASE("pbgi compare: a black reference is an error, not a pass") {
  const fs::path dir = scratch("compare_black");
  pbgi::write_image((dir / "b.exr").string(), pbgi::Image(8, 8));
  pbgi::write_image((dir / "a.exr").string(), pbgi::Image(8, 8));
  const Run r = run("compare a.exr b.exr", dir);
  CHECK(r.exit_code == 4);
  CHECK(r.err.find("b.exr: the reference is black in every compared pixel") != std::string::npos);
}

TEST_CASE("pbgi compare: --help is the usage, listed in pbgi --help") {
  const fs::path dir = scratch("compare_help");
  const Run r = run("compare --help", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.out.rfind("usage: pbgi compare A B [options]", 0) == 0);
  CHECK(run("--help", dir).out.find("pbgi compare A B [options]") != std::string::npos);
}

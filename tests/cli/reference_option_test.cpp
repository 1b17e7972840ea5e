// --reference pathtrace and --transfer visibility as a user runs them: lit images with their
// summaries, the same bits for any thread count, and bad values as one error line with nothing
// written.
#include <doctest/doctest.h>

#include <cstring>

#include "core/image_io.h"
#include "tests/cli/program_run.h"

using namespace pbgi::test;

TEST_CASE("Program: --reference pathtrace writes a lit EXR and PNG of the default scene, the same for any thread count") {
  fs::path dir = scratch("reference");
  Run exr = run("--reference pathtrace --spp 4 --width 32 --height 24 --threads 1 -o ref.exr", dir);
  REQUIRE(exr.exit_code == 0);
  CHECK(lines(exr.err) >= 1);
  for (const char* field : {"reference=pathtrace", "spp=4", "rays=", "Mrays/s=", "trace="})
    CHECK(exr.err.find(field) != std::string::npos);
  Run again = run("--reference pathtrace --spp 4 --width 32 --height 24 --threads 3 --quiet -o ref3.exr", dir);
  REQUIRE(again.exit_code == 0);
  CHECK(again.err.empty());
  const pbgi::Image a = pbgi::read_float_image((dir / "ref.exr").string());
  const pbgi::Image b = pbgi::read_float_image((dir / "ref3.exr").string());
  REQUIRE(a.width == 32);
  REQUIRE(a.height == 24);
  double sum = 0;
  for (const auto& p : a.pixels) sum += p.x + p.y + p.z;
  CHECK(sum / a.pixels.size() > 0.05);  // lit
  CHECK(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(pbgi::vec3)) == 0);
  // The PNG is the EXR encoded; --exposure scales the linear radiance as it does PBGI's
  Run png = run("--reference pathtrace --spp 4 --width 32 --height 24 --quiet -o ref.png", dir);
  REQUIRE(png.exit_code == 0);
  CHECK(pbgi::to_srgb8(a).rgb == pbgi::read_png8((dir / "ref.png").string()).rgb);
  Run bright = run("--reference pathtrace --spp 4 --width 32 --height 24 --quiet --exposure 2 -o bright.exr", dir);
  REQUIRE(bright.exit_code == 0);
  const pbgi::Image c = pbgi::read_float_image((dir / "bright.exr").string());
  for (std::size_t i = 0; i < a.pixels.size(); ++i) CHECK(c.pixels[i] == a.pixels[i] * 2.0f);
}

TEST_CASE("Program: --transfer visibility renders the default scene lit, the same for any thread count") {
  fs::path dir = scratch("transfer");
  Run one = run("--transfer visibility --samples 300 --width 32 --height 24 --threads 1 -o vis.exr", dir);
  REQUIRE(one.exit_code == 0);
  CHECK(one.err.find("transfer=visibility visibility_rays=") != std::string::npos);
  Run three = run("--transfer visibility --samples 300 --width 32 --height 24 --threads 3 --quiet -o vis3.exr", dir);
  REQUIRE(three.exit_code == 0);
  Run pbgi = run("--transfer pbgi --samples 300 --width 32 --height 24 --quiet -o pbgi.exr", dir);
  REQUIRE(pbgi.exit_code == 0);
  const pbgi::Image a = pbgi::read_float_image((dir / "vis.exr").string());
  const pbgi::Image b = pbgi::read_float_image((dir / "vis3.exr").string());
  const pbgi::Image c = pbgi::read_float_image((dir / "pbgi.exr").string());
  double sum = 0;
  for (const auto& p : a.pixels) sum += p.x + p.y + p.z;
  CHECK(sum / a.pixels.size() > 0.05);  // lit
  CHECK(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(pbgi::vec3)) == 0);
  CHECK(std::memcmp(a.pixels.data(), c.pixels.data(), a.pixels.size() * sizeof(pbgi::vec3)) != 0);  // another transfer
}

TEST_CASE("Program: bad --reference, --spp and --transfer values are one error line, nothing written") {
  fs::path dir = scratch("reference-bad");
  const char* cases[] = {
      "--reference pathtrace --spp 0 -o out.exr",
      "--reference pathtrace --spp -3 -o out.exr",
      "--reference pathtrace --spp 2000000 -o out.exr",
      "--reference pathtrace --spp many -o out.exr",
      "--reference pathtrace --spp",
      "--reference raytrace -o out.exr",
      "--reference",
      "--spp 16 -o out.exr",
      "--reference pathtrace --view samples -o out.exr",
      "--reference pathtrace --iteration-images it.png -o out.exr",
      "--transfer shadows -o out.exr",
      "--transfer",
      "--transfer visibility --reference pathtrace -o out.exr",
  };
  for (const char* args : cases) {
    CAPTURE(args);
    check_one_error_line(run(args, dir), dir, 0);
  }
  CHECK(run("--reference pathtrace --spp 0", dir).err.find("--spp 0: must be an integer from 1 to 1048576") != std::string::npos);
}

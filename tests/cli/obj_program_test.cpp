// The `pbgi` program on polygon OBJ + MTL files (tests/assets/obj/): the Cornell box's Ke light
// lights its walls in their colours, inconsistent winding still renders, textures and masks
// show where they should, and which OBJ files are cages (scenes/subdivision/obj_kind.h).
#include <doctest/doctest.h>

#include <string>

#include "core/image_io.h"
#include "tests/cli/program_run.h"

using namespace pbgi::test;  // NOLINT: the helpers of tests/cli/program_run.h

namespace {

const std::string kObj = "'" PBGI_ASSETS_DIR "/obj/";
const std::string kSmall = " --width 48 --height 48 --samples 800";

struct Rgb {
  double r = 0, g = 0, b = 0;
};

// The mean colour of the image's pixels in [x0, x1) x [y0, y1), as fractions of its size.
Rgb mean(const pbgi::Image8& im, double x0, double x1, double y0, double y1) {
  Rgb sum;
  int n = 0;
  for (int y = static_cast<int>(y0 * im.height); y < static_cast<int>(y1 * im.height); ++y)
    for (int x = static_cast<int>(x0 * im.width); x < static_cast<int>(x1 * im.width); ++x, ++n) {
      const std::size_t p = 3 * (static_cast<std::size_t>(y) * im.width + x);
      sum.r += im.rgb[p], sum.g += im.rgb[p + 1], sum.b += im.rgb[p + 2];
    }
  return {sum.r / n, sum.g / n, sum.b / n};
}

// The default camera looks into the box through its open side: the red wall fills the left
// edge of the image, the green one the right, the back wall the middle.
void check_cornell(const pbgi::Image8& im) {
  REQUIRE(im.width == 48);
  const Rgb left = mean(im, 0.08, 0.16, 0.4, 0.6), right = mean(im, 0.84, 0.92, 0.4, 0.6);
  const Rgb back = mean(im, 0.4, 0.6, 0.4, 0.6), floor = mean(im, 0.4, 0.6, 0.86, 0.92);
  CAPTURE(left.r);
  CAPTURE(left.g);
  CAPTURE(right.g);
  CAPTURE(back.r);
  CAPTURE(floor.r);
  CHECK(left.r > 40);
  CHECK(left.r > 2 * left.g);  // (sRGB-encoded: the linear ratio is larger)
  CHECK(left.r > 2 * left.b);
  CHECK(right.g > 40);
  CHECK(right.g > 1.5 * right.r);
  CHECK(right.g > 1.5 * right.b);
  CHECK(back.r > 40);  // white walls lit grey
  CHECK(std::abs(back.r - back.g) < 0.1 * back.r);
  CHECK(floor.r > 40);
}

}  // namespace

TEST_CASE("OBJ program: the Cornell box's Ke light lights its walls, red on the left, green on the right") {
  const fs::path dir = scratch("obj-cornell");
  Run r = run(kObj + "cornell_box.obj'" + kSmall + " -o box.png", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("cornell_box.obj is a polygon scene (it has no subdivision tags") != std::string::npos);
  CHECK(r.err.find("has no camera: using a default camera") != std::string::npos);
  CHECK(r.err.find("no light and no emissive material") == std::string::npos);  // its Ke lights it
  CHECK(r.err.find("warning") == std::string::npos);
  check_cornell(pbgi::read_png8((dir / "box.png").string()));
  // 1 thread is 2 threads, bit for bit
  REQUIRE(run(kObj + "cornell_box.obj'" + kSmall + " -o one.png --threads 1 --quiet", dir).exit_code == 0);
  CHECK(pbgi::read_png8((dir / "one.png").string()).rgb == pbgi::read_png8((dir / "box.png").string()).rgb);
}

TEST_CASE("OBJ program: faces wound inconsistently render lit, double-sided, and --single-sided culls them") {
  const fs::path dir = scratch("obj-winding");
  REQUIRE(run(kObj + "cornell_box_mixed_winding.obj'" + kSmall + " -o mixed.png --quiet", dir).exit_code == 0);
  check_cornell(pbgi::read_png8((dir / "mixed.png").string()));
  // Single-sided, the red wall (wound to face out of the box) is culled: the camera sees past it
  REQUIRE(run(kObj + "cornell_box_mixed_winding.obj'" + kSmall + " -o single.png --single-sided --quiet", dir).exit_code == 0);
  const Rgb left = mean(pbgi::read_png8((dir / "single.png").string()), 0.08, 0.16, 0.4, 0.6);
  CHECK(left.r < 1.5 * left.g + 1);
}

TEST_CASE("OBJ program: map_Kd shows the image upright, map_d and d cut masked faces away") {
  const fs::path dir = scratch("obj-textures");
  // The quad fills the image; its corners are the texture's texels (bilinear between them):
  // red, blue / green, white
  REQUIRE(run(kObj + "textured_quad.obj'" + kSmall + " -o quad.png --quiet", dir).exit_code == 0);
  const pbgi::Image8 quad = pbgi::read_png8((dir / "quad.png").string());
  const Rgb top_left = mean(quad, 0.06, 0.14, 0.06, 0.14), top_right = mean(quad, 0.86, 0.94, 0.06, 0.14);
  const Rgb bottom_left = mean(quad, 0.06, 0.14, 0.86, 0.94);
  CHECK(top_left.r > 40);
  CHECK(top_left.r > 4 * (top_left.g + top_left.b + 1));
  CHECK(top_right.b > 40);
  CHECK(top_right.b > 4 * (top_right.r + top_right.g + 1));
  CHECK(bottom_left.g > 40);
  CHECK(bottom_left.g > 4 * (bottom_left.r + bottom_left.b + 1));
  // Red quads in front of a green one: the left quarter red (map_d keeps it), the rest green
  REQUIRE(run(kObj + "masked_quads.obj'" + kSmall + " -o masked.png --quiet", dir).exit_code == 0);
  const pbgi::Image8 masked = pbgi::read_png8((dir / "masked.png").string());
  const Rgb kept = mean(masked, 0.12, 0.2, 0.45, 0.55), cut = mean(masked, 0.4, 0.48, 0.45, 0.55);
  const Rgb dissolved = mean(masked, 0.6, 0.85, 0.45, 0.55);
  CHECK(kept.r > 2 * kept.g);
  CHECK(cut.g > 2 * cut.r);
  CHECK(dissolved.g > 2 * dissolved.r);
}

TEST_CASE("OBJ program: cage or polygons by tags, name and options, --obj-as decides") {
  const fs::path dir = scratch("obj-kind");
  const std::string torus = "'" PBGI_ASSETS_DIR "/opensubdiv/shapes/catmark_torus.obj'";
  const std::string tagged = "'" PBGI_ASSETS_DIR "/opensubdiv/shapes/catmark_cube_creases0.obj'";
  const std::string box = kObj + "cornell_box.obj'";
  const std::string tiny = " --width 16 --height 16 --samples 100 --iterations 1 -o out.png";
  CHECK(run(torus + tiny, dir).err.find("is a subdivision cage (it is named like OpenSubdiv's shapes") != std::string::npos);
  CHECK(run(tagged + tiny, dir).err.find("is a subdivision cage (it has OpenSubdiv tag lines") != std::string::npos);
  CHECK(run(box + tiny + " --subdiv-rate 2", dir).err.find("is a subdivision cage (subdivision options are given") != std::string::npos);
  CHECK(run(box + tiny + " --obj-as cage", dir).err.find("is a subdivision cage (--obj-as") != std::string::npos);
  CHECK(run(torus + tiny + " --obj-as polygons", dir).err.find("is a polygon scene (--obj-as") != std::string::npos);
  // --obj-as and --single-sided are for OBJ files only; polygons take no subdivision options
  Run gltf = run("--obj-as cage" + tiny, dir);
  CHECK(gltf.exit_code == 1);
  CHECK(gltf.err == "pbgi: error: --obj-as: the default scene is not an OBJ file (glTF materials say whether they are double-sided)\n");
  Run both = run(box + tiny + " --obj-as polygons --subdiv-rate 2", dir);
  CHECK(both.exit_code == 1);
  CHECK(lines(both.err) == 1);
}

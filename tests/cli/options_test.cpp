// Command-line parsing: every bad value is one clear InputError.
#include "cli/options.h"

#include <doctest/doctest.h>

#include <vector>

#include "core/error.h"

using namespace pbgi;

namespace {
cli::Options parse(std::vector<const char*> args) {
  args.insert(args.begin(), "pbgi");
  return cli::parse_options(static_cast<int>(args.size()), args.data());
}
}  // namespace

TEST_CASE("Options: defaults render the built-in scene to render.png") {
  cli::Options o = parse({});
  CHECK(o.scene.empty());
  CHECK(o.output == "render.png");
  CHECK(o.width == 512);
  CHECK(o.iterations == 0);
  CHECK(o.use_groups);
  CHECK(o.proxy_ratio == 0.0f);
  CHECK(o.per_pixel);
  CHECK(!o.area_light);
}

TEST_CASE("Options: values are parsed") {
  cli::Options o = parse({"scene.glb", "-o", "x.exr", "--width", "640", "--height", "480", "--threads", "3",
                          "--iterations", "6", "--samples", "9000", "--exposure", "0.5", "--no-groups",
                          "--proxy-ratio", "0.25", "--no-per-pixel", "--area-light"});
  CHECK(o.scene == "scene.glb");
  CHECK(o.output == "x.exr");
  CHECK(o.width == 640);
  CHECK(o.height == 480);
  CHECK(o.threads == 3);
  CHECK(o.iterations == 6);
  CHECK(o.samples == 9000);
  CHECK(o.exposure == 0.5f);
  CHECK(!o.use_groups);
  CHECK(o.proxy_ratio == 0.25f);
  CHECK(!o.per_pixel);
  CHECK(o.area_light);
}

TEST_CASE("Options: bad input is rejected with a message naming the option") {
  CHECK_THROWS_WITH_AS(parse({"--frobnicate"}), doctest::Contains("--frobnicate: unknown option"), InputError);
  CHECK_THROWS_WITH_AS(parse({"--width", "0"}), doctest::Contains("--width 0: must be an integer from 1 to 16384"), InputError);
  CHECK_THROWS_WITH_AS(parse({"--width", "99999"}), doctest::Contains("--width 99999"), InputError);
  CHECK_THROWS_WITH_AS(parse({"--height", "12abc"}), doctest::Contains("--height 12abc"), InputError);
  CHECK_THROWS_WITH_AS(parse({"--height", "-5"}), doctest::Contains("--height -5"), InputError);
  CHECK_THROWS_WITH_AS(parse({"--threads"}), doctest::Contains("--threads: needs a value"), InputError);
  CHECK_THROWS_WITH_AS(parse({"a.gltf", "b.gltf"}), doctest::Contains("only one scene"), InputError);
  CHECK_THROWS_WITH_AS(parse({"--width", "16384", "--height", "16384"}), doctest::Contains("more than"), InputError);
  CHECK_THROWS_AS(parse({"--iterations", "0"}), InputError);
  CHECK_THROWS_WITH_AS(parse({"--proxy-ratio", "0"}), doctest::Contains("--proxy-ratio 0"), InputError);
  CHECK_THROWS_WITH_AS(parse({"--proxy-ratio", "2"}), doctest::Contains("--proxy-ratio 2"), InputError);
}

TEST_CASE("Options: --max-memory takes sizes with K, M, G or T, or bytes") {
  CHECK(parse({}).max_memory == 0);  // the default budget
  CHECK(parse({"--max-memory", "512M"}).max_memory == 512ull << 20);
  CHECK(parse({"--max-memory", "4G"}).max_memory == 4ull << 30);
  CHECK(parse({"--max-memory", "1.5g"}).max_memory == 3ull << 29);
  CHECK(parse({"--max-memory", "2097152"}).max_memory == 2097152);
  for (const char* bad : {"4Q", "", "G", "-1G", "0.5M", "1e9", "4GB", " 4G"}) {
    CAPTURE(bad);
    try {
      parse({"--max-memory", bad});
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).rfind(std::string("--max-memory ") + (*bad ? bad : "''") + ": must be a size like 512M", 0) == 0);
    }
  }
}

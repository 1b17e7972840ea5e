// core/error_ramp.h: the documented stops, the colours outside the ramp, and an image of them.
#include "core/error_ramp.h"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <set>

using Colour = std::array<std::uint8_t, 3>;

TEST_CASE("Error ramp: the five stops are the documented colours, at any scale") {
  for (float scale : {1.0f, 0.1f, 4.0f}) {
    CHECK(pbgi::error_ramp_colour(0.0f * scale, scale) == Colour{0, 0, 0});
    CHECK(pbgi::error_ramp_colour(0.25f * scale, scale) == Colour{0, 0, 255});
    CHECK(pbgi::error_ramp_colour(0.5f * scale, scale) == Colour{0, 255, 0});
    CHECK(pbgi::error_ramp_colour(0.75f * scale, scale) == Colour{255, 255, 0});
    CHECK(pbgi::error_ramp_colour(1.0f * scale, scale) == Colour{255, 0, 0});
  }
}

TEST_CASE("Error ramp: halfway between stops, above the scale, NaN and left-out pixels") {
  CHECK(pbgi::error_ramp_colour(0.125f, 1.0f) == Colour{0, 0, 128});
  CHECK(pbgi::error_ramp_colour(0.875f, 1.0f) == Colour{255, 128, 0});
  CHECK(pbgi::error_ramp_colour(1.01f, 1.0f) == Colour{255, 255, 255});
  CHECK(pbgi::error_ramp_colour(std::nanf(""), 1.0f) == Colour{255, 255, 255});
  CHECK(pbgi::error_ramp_colour(-1.0f, 1.0f) == Colour{128, 128, 128});
}

TEST_CASE("Error ramp: an image of rising errors has every pixel's colour from the ramp") {
  std::vector<float> error;
  for (int i = 0; i < 12; ++i) error.push_back(i / 10.0f);  // 0 .. 1.1
  error.push_back(-1.0f);
  const pbgi::Image8 im = pbgi::error_ramp_image(error, 13, 1, 1.0f);
  REQUIRE(im.rgb.size() == 39u);
  std::set<Colour> colours;
  for (std::size_t i = 0; i < error.size(); ++i) {
    const Colour c{im.rgb[3 * i], im.rgb[3 * i + 1], im.rgb[3 * i + 2]};
    CHECK(c == pbgi::error_ramp_colour(error[i], 1.0f));
    colours.insert(c);
  }
  CHECK(colours.size() == error.size());  // all distinct
}

// The material extras pbgi_per_pixel and pbgi_proxy_ratio (scenes/pbgi_extras.h), and their errors.
#include "scenes/pbgi_extras.h"

#include <doctest/doctest.h>

#include <string>

#include "scenes/gltf_loader.h"
#include "scenes_test_util.h"

using namespace pbgi;
using scenes::test::error_of;

namespace {

scenes::Material load_material(const std::string& material) { return scenes::test::load_first_material(material, "floor.gltf"); }

}  // namespace

TEST_CASE("pbgi extras: per-pixel flag and proxy ratio are read, defaults otherwise") {
  const scenes::Material plain = load_material("{}");
  CHECK(!plain.per_pixel_gi);
  CHECK(plain.proxy_ratio == 0.0f);
  const scenes::Material flagged = load_material("{\"extras\":{\"pbgi_per_pixel\":true,\"pbgi_proxy_ratio\":0.25}}");
  CHECK(flagged.per_pixel_gi);
  CHECK(flagged.proxy_ratio == 0.25f);
  CHECK(!load_material("{\"extras\":{\"pbgi_per_pixel\":false}}").per_pixel_gi);
}

TEST_CASE("pbgi extras: bad values are one error naming the file, the material and the property") {
  const std::string not_bool = error_of([] { load_material("{\"extras\":{\"pbgi_per_pixel\":1}}"); });
  CHECK(not_bool.find("floor.gltf") != std::string::npos);
  CHECK(not_bool.find("materials[0]") != std::string::npos);
  CHECK(not_bool.find("pbgi_per_pixel must be true or false") != std::string::npos);
  for (const char* ratio : {"0", "1.5", "-0.2", "\"half\""}) {
    const std::string e = error_of([&] { load_material(std::string("{\"extras\":{\"pbgi_proxy_ratio\":") + ratio + "}}"); });
    CHECK_MESSAGE(e.find("pbgi_proxy_ratio must be a number in (0, 1]") != std::string::npos, ratio << ": " << e);
  }
}

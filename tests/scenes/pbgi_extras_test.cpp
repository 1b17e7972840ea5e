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
  CHECK(!plain.per_pixel_source);
  CHECK(load_material("{\"extras\":{\"pbgi_per_pixel_source\":true}}").per_pixel_source);
  const std::string not_bool = error_of([] { load_material("{\"extras\":{\"pbgi_per_pixel_source\":\"yes\"}}"); });
  CHECK(not_bool.find("floor.gltf: materials[0]: extras.pbgi_per_pixel_source must be true or false") != std::string::npos);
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

namespace {

// Two one-triangle meshes sharing one accessor; mesh 0 is drawn by node 0 with `render_extras` on
// its primitive; mesh 1 is a triangle, or a point when `proxy_is_point`.
std::string two_mesh_gltf(const std::string& render_extras, bool proxy_is_point = false) {
  std::string text = scenes::test::triangle_gltf();
  const std::string one = "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]";
  const std::string two = "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"extras\":" + render_extras +
                          "}]},{\"primitives\":[{\"attributes\":{\"POSITION\":0}" +
                          (proxy_is_point ? ",\"mode\":0" : "") + "}]}]";
  return text.replace(text.find(one), one.size(), two);
}

scenes::Scene load_two_meshes(const std::string& render_extras, bool proxy_is_point = false) {
  return scenes::load_gltf_text(two_mesh_gltf(render_extras, proxy_is_point), "proxied.gltf", "", [](const std::string&) {});
}

}  // namespace

TEST_CASE("pbgi extras: a primitive's pbgi_proxy_mesh attaches that mesh, posed, and the proxy is not drawn") {
  const scenes::Scene plain = load_two_meshes("{}");
  REQUIRE(plain.primitives.size() == 1);
  CHECK(!plain.primitives[0].artist_proxy);
  const scenes::Scene proxied = load_two_meshes("{\"pbgi_proxy_mesh\":1}");
  REQUIRE(proxied.primitives.size() == 1);
  REQUIRE(proxied.primitives[0].artist_proxy);
  const scenes::Primitive& proxy = *proxied.primitives[0].artist_proxy;
  CHECK(proxy.name == "meshes[1]");
  CHECK(proxy.positions == proxied.primitives[0].positions);
  CHECK(proxy.indices.size() == 3);
  CHECK(proxy.normals.size() == 3);
  CHECK(proxy.tangents.size() == 3);
}

TEST_CASE("pbgi extras: a bad pbgi_proxy_mesh is one error naming the file, the primitive and the problem") {
  struct Bad {
    const char* extras;
    bool proxy_is_point;
    const char* problem;
  };
  for (const Bad& bad : {Bad{"{\"pbgi_proxy_mesh\":7}", false, "mesh 7 does not exist (the file has 2 meshes)"},
                         Bad{"{\"pbgi_proxy_mesh\":\"mesh\"}", false, "pbgi_proxy_mesh must be a mesh index"},
                         Bad{"{\"pbgi_proxy_mesh\":0}", false, "pbgi_proxy_mesh names the primitive's own mesh"},
                         Bad{"{\"pbgi_proxy_mesh\":1}", true, "pbgi_proxy_mesh: mesh 1 has no triangles"}}) {
    const std::string e = error_of([&] { load_two_meshes(bad.extras, bad.proxy_is_point); });
    CHECK_MESSAGE(e.find("proxied.gltf: meshes[0].primitives[0]: extras.") == 0, bad.extras << ": " << e);
    CHECK_MESSAGE(e.find(bad.problem) != std::string::npos, bad.extras << ": " << e);
  }
}

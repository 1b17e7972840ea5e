// The glTF loader on real files and on broken ones: broken input gives one InputError that names
// the file and the element, never a crash.
#include "scenes/gltf_loader.h"

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "scenes_test_util.h"

using namespace pbgi;
using scenes::test::triangle_gltf;

namespace {

const std::string kAssets = PBGI_ASSETS_DIR;
void ignore(const std::string&) {}

std::string error_of(const std::string& text) {
  try {
    scenes::load_gltf_text(text, "broken.gltf", "", ignore);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("glTF loader: a minimal triangle loads, gets flat normals and a tangent frame") {
  scenes::Scene scene = scenes::load_gltf_text(triangle_gltf(), "tri.gltf", "", ignore);
  REQUIRE(scene.primitives.size() == 1);
  const auto& p = scene.primitives[0];
  CHECK(p.indices.size() == 3);
  REQUIRE(p.normals.size() == 3);
  CHECK(p.normals[0].z == doctest::Approx(1.0f));
  CHECK(glm::dot(vec3(p.tangents[0]), p.normals[0]) == doctest::Approx(0.0f));
  CHECK(!scene.camera);
}

TEST_CASE("glTF loader: the Khronos Box (external .bin, node matrix) and the Bevy Cornell box load") {
  scenes::Scene box = scenes::load_gltf_file(kAssets + "/khronos/Box/glTF/Box.gltf", ignore);
  CHECK(box.triangle_count() == 12);
  // Box.gltf's root node rotates y-up to z-up and back: the bounds stay a unit cube.
  scenes::Bounds b = box.bounds();
  CHECK(b.hi.x - b.lo.x == doctest::Approx(1.0f));
  scenes::Scene glb = scenes::load_gltf_file(kAssets + "/khronos/Box/glTF-Binary/Box.glb", ignore);
  CHECK(glb.triangle_count() == 12);
  scenes::Scene bevy = scenes::load_gltf_file(kAssets + "/cornell/bevy/CornellBox.glb", ignore);
  CHECK(bevy.triangle_count() == 36);
  CHECK(!bevy.camera);
  bool has_light = false;
  for (const auto& m : bevy.materials) has_light |= m.emission.x == doctest::Approx(100.0f);
  CHECK(has_light);  // emissiveFactor 1 x KHR_materials_emissive_strength 100
}

TEST_CASE("glTF loader: broken files give one error naming the file and the element") {
  SUBCASE("missing file") {
    CHECK_THROWS_WITH_AS(scenes::load_gltf_file("/nonexistent/scene.gltf", ignore),
                         doctest::Contains("/nonexistent/scene.gltf: no such file"), InputError);
  }
  SUBCASE("truncated JSON") {
    std::string text = triangle_gltf();
    std::string e = error_of(text.substr(0, text.size() / 2));
    CHECK(e.find("broken.gltf") == 0);
  }
  SUBCASE("not JSON at all") { CHECK(error_of("this is not glTF").find("broken.gltf") == 0); }
  SUBCASE("buffer too short for its view") {
    std::string text = triangle_gltf("AAAAAAAAAAAAAAAA");  // 12 bytes, byteLength says 36
    CHECK(!error_of(text).empty());
  }
  SUBCASE("accessor larger than its buffer view") {
    std::string text = triangle_gltf();
    text.replace(text.find("\"count\":3"), 9, "\"count\":4");
    CHECK(error_of(text).find("accessors[0]") != std::string::npos);
  }
  SUBCASE("index out of range") {
    // Indices 0, 1, 9 (unsigned shorts, base64 "AAABAAkA") for a 3-vertex triangle.
    std::string text = triangle_gltf();
    auto replace = [&](const std::string& from, const std::string& to) {
      REQUIRE(text.find(from) != std::string::npos);
      text.replace(text.find(from), from.size(), to);
    };
    replace("{\"POSITION\":0}", "{\"POSITION\":0},\"indices\":1");
    replace("\"max\":[1,1,0]}", "\"max\":[1,1,0]},{\"bufferView\":1,\"componentType\":5123,\"count\":3,\"type\":\"SCALAR\"}");
    replace("{\"buffer\":0,\"byteLength\":36}", "{\"buffer\":0,\"byteLength\":36},{\"buffer\":1,\"byteLength\":6}");
    text.insert(text.rfind("]}"), ",{\"byteLength\":6,\"uri\":\"data:application/octet-stream;base64,AAABAAkA\"}");
    std::string e = error_of(text);
    CHECK(e.find("meshes[0].primitives[0]") != std::string::npos);
    CHECK(e.find("index 9") != std::string::npos);
  }
  SUBCASE("NaN position") {
    // The first x is 0x7fc00000 (a quiet NaN).
    std::string e = error_of(triangle_gltf("AADAfwAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"));
    CHECK(e.find("accessors[0]") != std::string::npos);
    CHECK(e.find("not a finite number") != std::string::npos);
  }
  SUBCASE("unknown required extension") {
    std::string e = error_of(triangle_gltf("AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA",
                                           "\"extensionsRequired\":[\"EXT_made_up\"],\"extensionsUsed\":[\"EXT_made_up\"],"));
    CHECK(e.find("EXT_made_up") != std::string::npos);
  }
}

TEST_CASE("glTF loader: a truncated GLB file is an error, not a crash") {
  std::ifstream in(kAssets + "/khronos/Box/glTF-Binary/Box.glb", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(bytes.size() > 100);
  std::string path = PBGI_BINARY_DIR "/truncated_box.glb";
  {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  CHECK_THROWS_WITH_AS(scenes::load_gltf_file(path, ignore), doctest::Contains("truncated_box.glb"), InputError);
  std::remove(path.c_str());
}

TEST_CASE("glTF loader: cameras are chosen by index or name, a bad choice names what exists") {
  const std::string path = kAssets + "/khronos/Cameras/glTF/Cameras.gltf";
  auto camera = [](const char* c) {
    scenes::SceneSelection s;
    s.camera = c;
    return s;
  };
  auto scene_named = [](const char* name) {
    scenes::SceneSelection s;
    s.scene = name;
    return s;
  };
  scenes::Scene first = scenes::load_gltf_file(path, ignore);
  REQUIRE(first.camera);
  CHECK(first.camera->type == scenes::Camera::Type::Perspective);
  CHECK(first.camera->yfov == doctest::Approx(0.7f));
  scenes::Scene second = scenes::load_gltf_file(path, ignore, camera("1"));
  REQUIRE(second.camera);
  CHECK(second.camera->type == scenes::Camera::Type::Orthographic);
  CHECK(second.camera->ymag == doctest::Approx(1.0f));
  CHECK_THROWS_WITH_AS(scenes::load_gltf_file(path, ignore, camera("7")), doctest::Contains("camera 7 does not exist"), InputError);
  CHECK_THROWS_WITH_AS(scenes::load_gltf_file(path, ignore, camera("wide")), doctest::Contains("no camera named 'wide'"), InputError);
  CHECK_THROWS_WITH_AS(scenes::load_gltf_file(path, ignore, scene_named("3")), doctest::Contains("scene 3 does not exist"), InputError);
  CHECK(scenes::load_gltf_file(path, ignore, scene_named("0")).triangle_count() == first.triangle_count());
}

TEST_CASE("glTF loader: KHR_lights_punctual lights are placed by their nodes") {
  std::string text = triangle_gltf("AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA",
                                   "\"extensionsUsed\":[\"KHR_lights_punctual\"],\"extensions\":{\"KHR_lights_punctual\":{\"lights\":["
                                   "{\"type\":\"spot\",\"name\":\"lamp\",\"color\":[1,0.5,0.25],\"intensity\":40,"
                                   "\"spot\":{\"innerConeAngle\":0.1,\"outerConeAngle\":0.4}}]}},");
  // A second root node carries the light, 2 units up, turned to point down (-90 degrees about x).
  text.replace(text.find("\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}]"), 45,
               "\"scenes\":[{\"nodes\":[0,1]}],\"nodes\":[{\"mesh\":0},{\"translation\":[0,2,0],"
               "\"rotation\":[-0.70710678,0,0,0.70710678],\"extensions\":{\"KHR_lights_punctual\":{\"light\":0}}}]");
  scenes::Scene scene = scenes::load_gltf_text(text, "lights.gltf", "", ignore);
  REQUIRE(scene.lights.size() == 1);
  const scenes::Light& light = scene.lights[0];
  CHECK(light.type == scenes::Light::Type::Spot);
  CHECK(light.name == "lamp");
  CHECK(light.intensity == 40.0f);
  CHECK(light.colour.y == 0.5f);
  CHECK(light.position.y == doctest::Approx(2.0f));
  CHECK(light.direction.y == doctest::Approx(-1.0f));
  CHECK(light.outer_cone == doctest::Approx(0.4f));
  // A light index that does not exist is an error naming it.
  std::string bad = text;
  bad.replace(bad.find("{\"light\":0}"), 11, "{\"light\":5}");
  CHECK(error_of(bad).find("lights[5]") != std::string::npos);
}

TEST_CASE("glTF loader: a missing or undecodable image is a warning, and materials keep their factors") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PBGI_BINARY_DIR) / "broken-image";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path source = fs::path(kAssets) / "khronos/BoxTextured/glTF";
  fs::copy_file(source / "BoxTextured.gltf", dir / "BoxTextured.gltf");
  fs::copy_file(source / "BoxTextured0.bin", dir / "BoxTextured0.bin");
  auto load = [&](std::vector<std::string>& warnings) {
    return scenes::load_gltf_file((dir / "BoxTextured.gltf").string(), [&](const std::string& w) { warnings.push_back(w); });
  };
  SUBCASE("missing") {
    std::vector<std::string> warnings;
    scenes::Scene scene = load(warnings);
    REQUIRE(!warnings.empty());
    CHECK(warnings[0].find("CesiumLogoFlat.png") != std::string::npos);
    REQUIRE(scene.textures.size() == 1);
    CHECK(!scene.textures[0].image);
  }
  SUBCASE("undecodable") {
    std::ofstream(dir / "CesiumLogoFlat.png") << "this is not a PNG";
    std::vector<std::string> warnings;
    scenes::Scene scene = load(warnings);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].find("images[0]: cannot decode image") != std::string::npos);
    CHECK(!scene.textures[0].image);
  }
  SUBCASE("present") {
    fs::copy_file(source / "CesiumLogoFlat.png", dir / "CesiumLogoFlat.png");
    std::vector<std::string> warnings;
    scenes::Scene scene = load(warnings);
    CHECK(warnings.empty());
    REQUIRE(scene.textures[0].image);
    CHECK(scene.textures[0].image->width > 0);
    CHECK(scene.materials[0].base_colour_texture.texture == 0);
    CHECK(scene.primitives[0].uvs.size() == 1);
  }
}

TEST_CASE("glTF loader: points are skipped with a warning, degenerate triangles load") {
  std::string points = triangle_gltf();
  const std::string primitive = "{\"attributes\":{\"POSITION\":0}}";
  points.replace(points.find(primitive), primitive.size(), "{\"attributes\":{\"POSITION\":0},\"mode\":0}");
  std::vector<std::string> warnings;
  scenes::Scene scene = scenes::load_gltf_text(points, "points.gltf", "", [&](const std::string& w) { warnings.push_back(w); });
  CHECK(scene.primitives.empty());
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("meshes[0].primitives[0]: points and lines are not rendered") != std::string::npos);
  // Three identical vertices: a zero-area triangle with a fallback normal, no NaN.
  scenes::Scene degenerate = scenes::load_gltf_text(triangle_gltf("AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA"), "d.gltf", "", ignore);
  REQUIRE(degenerate.primitives.size() == 1);
  for (const auto& n : degenerate.primitives[0].normals) CHECK(glm::dot(n, n) == doctest::Approx(1.0f));
}

TEST_CASE("glTF loader: a missing external buffer is an error naming the file") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PBGI_BINARY_DIR) / "missing-buffer";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(kAssets) / "khronos/Box/glTF/Box.gltf", dir / "Box.gltf");
  const std::string path = (dir / "Box.gltf").string();
  CHECK_THROWS_WITH_AS(scenes::load_gltf_file(path, ignore), doctest::Contains(path.c_str()), InputError);
  // Present but too short: cut to half its length.
  std::ifstream in(fs::path(kAssets) / "khronos/Box/glTF/Box0.bin", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "Box0.bin", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  CHECK_THROWS_WITH_AS(scenes::load_gltf_file(path, ignore), doctest::Contains(path.c_str()), InputError);
}

TEST_CASE("glTF: a primitive is animated when the animation moves its node, an ancestor or a joint of its skin") {
  // (Primitive::animated, the solver's hint gi::Sample::moves)
  auto animated = [](const std::string& file, const std::string& animation) {
    pbgi::scenes::SceneSelection selection;
    selection.animation = animation;
    const pbgi::scenes::Scene scene = pbgi::scenes::load_gltf_file(kAssets + "/khronos/" + file, [](const std::string&) {}, selection);
    std::vector<bool> out;
    for (const pbgi::scenes::Primitive& p : scene.primitives) out.push_back(p.animated);
    return out;
  };
  // BoxAnimated: the outer box (node 3) is static, the inner one (node 2, under the translated node 0) turns
  CHECK(animated("BoxAnimated/glTF-Binary/BoxAnimated.glb", "") == std::vector<bool>{false, true});
  CHECK(animated("BoxAnimated/glTF-Binary/BoxAnimated.glb", "none") == std::vector<bool>{false, false});
  // CesiumMan: skinned, its animation turns the joints (not the mesh's node)
  CHECK(animated("CesiumMan/glTF-Binary/CesiumMan.glb", "") == std::vector<bool>{true});
  CHECK(animated("CesiumMan/glTF-Binary/CesiumMan.glb", "none") == std::vector<bool>{false});
}

TEST_CASE("glTF: a scene its animation moves measures its lights by its bounds at time 0, at every time") {
  // (Scene::reference_bounds: the lights sized by the scene's extent stay put while it animates)
  auto at = [](const std::string& animation, float time) {
    pbgi::scenes::SceneSelection selection;
    selection.animation = animation;
    selection.time = time;
    return pbgi::scenes::load_gltf_file(kAssets + "/khronos/BoxAnimated/glTF-Binary/BoxAnimated.glb",
                                        [](const std::string&) {}, selection);
  };
  const pbgi::scenes::Scene zero = at("", 0.0f), later = at("", 1.5f);
  REQUIRE(zero.reference_bounds);
  REQUIRE(later.reference_bounds);
  auto same = [](const pbgi::scenes::Bounds& a, const pbgi::scenes::Bounds& b) {
    return a.lo == b.lo && a.hi == b.hi && a.empty == b.empty;
  };
  CHECK(same(*zero.reference_bounds, zero.bounds()));
  CHECK(!same(later.bounds(), zero.bounds()));  // the inner box has moved out of the first bounds
  CHECK(same(*later.reference_bounds, zero.bounds()));
  CHECK(same(later.light_bounds(), zero.bounds()));
  // Nothing moves in the rest pose: the bounds themselves
  CHECK(!at("none", 1.5f).reference_bounds);
  // A sequence measures the bounds at time 0 once and hands them to every frame's instantiate,
  // which then poses the scene once: they are what it keeps (here deliberately others)
  const pbgi::scenes::GltfAsset asset =
      pbgi::scenes::load_gltf_asset_file(kAssets + "/khronos/BoxAnimated/glTF-Binary/BoxAnimated.glb",
                                         [](const std::string&) {});
  pbgi::scenes::SceneSelection frame;
  frame.time = 1.5f;
  pbgi::scenes::Bounds given = zero.bounds();
  CHECK(same(*pbgi::scenes::instantiate(asset, frame, given).reference_bounds, zero.bounds()));
  given.hi.x += 1.0f;
  CHECK(same(*pbgi::scenes::instantiate(asset, frame, given).reference_bounds, given));
  frame.time = 0.0f;  // (at time 0 they are the scene's own)
  CHECK(same(*pbgi::scenes::instantiate(asset, frame, given).reference_bounds, zero.bounds()));
}

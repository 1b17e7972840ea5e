// Groups and dependency weights from glTF extras (scenes/group_extras.h): assignment by node
// with inheritance, constant and animated weights, and one clear error for each malformed extra.
#include "scenes/group_extras.h"

#include <doctest/doctest.h>

#include <string>
#include <utility>

#include "scenes/gltf_loader.h"
#include "scenes_test_util.h"

namespace pbgi::scenes {
namespace {

void ignore(const std::string&) {}

// Nodes: 0 "a" (group room_a) with child 1 (a triangle, inherits room_a); 2 (a triangle, group
// room_b) with child 3 (a point light, inherits room_b); 4 (a triangle, no group: default).
// `dependencies` is the scene's pbgi_dependencies value; `group_b` node 2's pbgi_group value.
std::string grouped_gltf(const std::string& dependencies, const std::string& group_b = "\"room_b\"") {
  const std::string extras = dependencies.empty() ? "" : ",\"extras\":{\"pbgi_dependencies\":" + dependencies + "}";
  return "{\"asset\":{\"version\":\"2.0\"},"
         "\"extensionsUsed\":[\"KHR_lights_punctual\"],"
         "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"point\",\"intensity\":1}]}},"
         "\"scenes\":[{\"nodes\":[0,2,4]" + extras + "}],"
         "\"nodes\":[{\"name\":\"a\",\"children\":[1],\"extras\":{\"pbgi_group\":\"room_a\"}},{\"mesh\":0},"
         "{\"mesh\":0,\"children\":[3],\"extras\":{\"pbgi_group\":" + group_b + "}},"
         "{\"extensions\":{\"KHR_lights_punctual\":{\"light\":0}}},{\"mesh\":0}],"
         "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
         "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
         "\"min\":[0,0,0],\"max\":[1,1,0]}],"
         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
         "\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,"
         "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA\"}]}";
}

Scene load_at(const std::string& text, float time) {
  SceneSelection selection;
  selection.time = time;
  return load_gltf_text(text, "rooms.gltf", "", ignore, selection);
}

std::string error_of(const std::string& text) {
  return test::error_of([&] { load_at(text, 0.0f); });
}

TEST_CASE("Groups: nodes name their group, children inherit it, lights take their node's") {
  const Scene scene = load_at(grouped_gltf(""), 0.0f);
  CHECK(scene.group_names == std::vector<std::string>{"default", "room_a", "room_b"});
  REQUIRE(scene.primitives.size() == 3);
  CHECK(scene.primitives[0].group == 1);  // node 1, inherited from node 0
  CHECK(scene.primitives[1].group == 2);  // node 2
  CHECK(scene.primitives[2].group == 0);  // node 4, no group anywhere above it
  REQUIRE(scene.lights.size() == 1);
  CHECK(scene.lights[0].group == 2);  // node 3, inherited from node 2
  CHECK(scene.group_weights.empty());  // no pbgi_dependencies: every weight 1
}

TEST_CASE("Groups: constant and animated weights, evaluated at the posed time, unlisted pairs 1") {
  const std::string text = grouped_gltf(
      "{\"room_b\":{\"room_a\":{\"times\":[1,3],\"values\":[1,0]},\"default\":0.25},\"room_a\":{\"room_b\":0}}");
  auto weight = [&](float time, int receiver, int emitter) {
    const Scene scene = load_at(text, time);
    REQUIRE(scene.group_weights.size() == 9);
    return scene.group_weights[receiver * 3 + emitter];
  };
  CHECK(weight(0.0f, 2, 1) == 1.0f);   // before the first key: clamped
  CHECK(weight(1.0f, 2, 1) == 1.0f);
  CHECK(weight(2.0f, 2, 1) == 0.5f);   // linear between the keys
  CHECK(weight(2.5f, 2, 1) == 0.25f);
  CHECK(weight(3.0f, 2, 1) == 0.0f);
  CHECK(weight(9.0f, 2, 1) == 0.0f);   // after the last key: clamped
  CHECK(weight(2.0f, 2, 0) == 0.25f);  // "default" names group 0
  CHECK(weight(2.0f, 1, 2) == 0.0f);
  CHECK(weight(2.0f, 1, 0) == 1.0f);   // not listed
  CHECK(weight(2.0f, 0, 2) == 1.0f);
  CHECK(weight(2.0f, 2, 2) == 1.0f);
}

// The message of loading grouped_gltf(dependencies, group_b) starts with the file and contains
// `expected`.
void check_error(const std::string& dependencies, const std::string& group_b, const std::string& expected) {
  CAPTURE(dependencies);
  CAPTURE(group_b);
  const std::string message = error_of(grouped_gltf(dependencies, group_b));
  CHECK(message.rfind("rooms.gltf: ", 0) == 0);
  CHECK_MESSAGE(message.find(expected) != std::string::npos, message);
}

TEST_CASE("Groups: malformed extras are one error naming the file and the entry") {
  // {pbgi_dependencies value, what the message must say}
  const std::pair<std::string, std::string> dependency_errors[] = {
      {R"({"room_c":{"room_a":1}})", "pbgi_dependencies.room_c: no group named 'room_c'"},
      {R"({"room_b":{"attic":1}})", "pbgi_dependencies.room_b.attic: no group named 'attic'"},
      {R"({"room_b":{"room_a":1.5}})", "room_b.room_a: weight 1.500000 is outside [0, 1]"},
      {R"({"room_b":{"room_a":-0.1}})", "outside [0, 1]"},
      {R"({"room_b":{"room_a":"half"}})", "must be a number or a track"},
      {R"({"room_b":{"room_a":{"times":[0,1],"values":[1]}}})", "2 times but 1 values"},
      {R"({"room_b":{"room_a":{"times":[1,1],"values":[1,0]}}})", "times[1]: times must be strictly increasing"},
      {R"({"room_b":{"room_a":{"times":[0]}}})", "must be a number or a track"},
      {R"({"room_b":{"room_a":{"times":[0,1],"values":[1,2]}}})", "values[1]: weight 2.000000 is outside"},
      {R"({"room_b":0.5})", "pbgi_dependencies.room_b: must be an object"},
      {"[1]", "pbgi_dependencies: must be an object"},
  };
  for (const auto& [dependencies, expected] : dependency_errors) check_error(dependencies, "\"room_b\"", expected);
  for (const char* group : {"7", "\"\""}) check_error("", group, "nodes[2].extras.pbgi_group: must be a non-empty string");
}

}  // namespace
}  // namespace pbgi::scenes

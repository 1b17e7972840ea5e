// tests scenes/subdivision_extras.h and scenes/subdivision/gltf_subdivision.h: glTF meshes marked
// as subdivision surfaces: the extras parse, bad values are one InputError, the cage is the
// welded triangle mesh, and a deforming cage reuses its topology and matches a fresh build (on
// any thread count) bit for bit.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "scenes/gltf_loader.h"
#include "scenes/subdivision/gltf_subdivision.h"
#include "subdivision_test_util.h"

using namespace pbgi;
using namespace pbgi::scenes::subdivision;
using namespace pbgi::scenes::subdivision::test;

namespace {

// An octahedron of radius 1 (8 triangles, indexed); vertex 6 repeats vertex 0's position, as a
// uv seam would, and the cage must weld it. `extras` is the mesh's extras object.
std::string octahedron_gltf(const std::string& extras) {
  return "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
         "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}],\"extras\":" + extras + "}],"
         "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":7,\"type\":\"VEC3\","
         "\"min\":[-1,-1,-1],\"max\":[1,1,1]},"
         "{\"bufferView\":1,\"componentType\":5123,\"count\":24,\"type\":\"SCALAR\"}],"
         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":84},{\"buffer\":0,\"byteOffset\":84,\"byteLength\":48}],"
         "\"buffers\":[{\"byteLength\":132,\"uri\":\"data:application/octet-stream;base64,"
         "AACAPwAAAAAAAAAAAACAvwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAgL8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIC/"
         "AACAPwAAAAAAAAAAAAACAAQAAgABAAQAAQADAAQAAwAGAAQAAgAAAAUAAQACAAUAAwABAAUABgADAAUA\"}]}";
}

scenes::Scene load(const std::string& extras) {
  return scenes::load_gltf_text(octahedron_gltf(extras), "octahedron.gltf", "", ignore_warning, {});
}

std::string error_of(const std::string& extras) {
  try {
    load(extras);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("glTF subdivision: the extras mark every primitive of the mesh, with defaults") {
  const scenes::Scene plain = load("{}");
  REQUIRE(plain.primitives.size() == 1);
  CHECK_FALSE(plain.primitives[0].subdivision);
  const scenes::Scene marked = load("{\"pbgi_subdivision\":{\"scheme\":\"catmark\",\"level\":3}}");
  REQUIRE(marked.primitives[0].subdivision);
  CHECK(marked.primitives[0].subdivision->scheme == "catmark");
  CHECK(marked.primitives[0].subdivision->level == 3);
  // tinygltf drops empty objects from extras, so a mark names at least one key.
  const scenes::Scene default_scheme = load("{\"pbgi_subdivision\":{\"level\":1}}");
  REQUIRE(default_scheme.primitives[0].subdivision);
  CHECK(default_scheme.primitives[0].subdivision->scheme == "loop");
  const scenes::Scene default_level = load("{\"pbgi_subdivision\":{\"scheme\":\"bilinear\"}}");
  REQUIRE(default_level.primitives[0].subdivision);
  CHECK(default_level.primitives[0].subdivision->level == 2);
}

TEST_CASE("glTF subdivision: bad extras are one InputError naming the file, the mesh and the key") {
  const std::string where = "octahedron.gltf: meshes[0].extras.pbgi_subdivision";
  CHECK(error_of("{\"pbgi_subdivision\":2}").find(where + ": must be an object") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"scheme\":\"butterfly\"}}").find(where + ".scheme: must be") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"scheme\":3}}").find(where + ".scheme: must be") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"level\":7}}").find(where + ".level: must be an integer from 0 to 6") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"level\":-1}}").find(where + ".level") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"level\":1.5}}").find(where + ".level") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"level\":\"2\"}}").find(where + ".level") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"levels\":2}}").find(where + ": unknown key 'levels'") == 0);
  CHECK(error_of("{\"pbgi_subdivision\":{\"level\":2}}").empty());
}

TEST_CASE("glTF subdivision: the cage is the welded triangle mesh, tessellated 2^level per edge, GI on its faces") {
  scenes::Scene scene = load("{\"pbgi_subdivision\":{\"scheme\":\"loop\",\"level\":2}}");
  GltfSubdivision subdivision;
  subdivision.apply(scene);
  REQUIRE(scene.primitives.size() == 1);
  const scenes::Primitive& p = scene.primitives[0];
  CHECK_FALSE(p.subdivision);
  REQUIRE(p.cage_gi);
  CHECK(p.cage_gi->samples.size() == 8);
  CHECK(p.cage_gi->to_cage_vertices.rows() == 6);  // vertex 6 welded to vertex 0: a closed cage
  CHECK(p.indices.size() / 3 == 8 * 16);
  // Loop's limit surface of the octahedron lies inside it and is closed around the origin.
  for (const vec3& v : p.positions) {
    CHECK(std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z) <= 1.0f + 1e-6f);
    CHECK(glm::length(v) > 0.3f);
  }
}

TEST_CASE("glTF subdivision: a deforming cage reuses its topology and matches a fresh build on two threads bit for bit") {
  const std::string extras = "{\"pbgi_subdivision\":{\"scheme\":\"catmark\",\"level\":2}}";
  GltfSubdivision cached;
  scenes::Scene first = load(extras);
  cached.apply(first);
  // The same primitive deformed (as skinning or morph targets would): stretched and sheared.
  scenes::Scene deformed = load(extras);
  for (vec3& v : deformed.primitives[0].positions) v = vec3(1.5f * v.x + 0.25f * v.z, v.y, 0.5f * v.z);
  scenes::Scene fresh_scene = deformed;
  cached.apply(deformed);
  CHECK(cached.topology_builds() == 1);
  GltfSubdivision fresh;
  ThreadPool two(2);
  fresh.apply(fresh_scene, &two);
  CHECK(fresh.topology_builds() == 1);
  const scenes::Primitive &a = deformed.primitives[0], &b = fresh_scene.primitives[0];
  CHECK(a.positions == b.positions);
  CHECK(a.normals == b.normals);
  CHECK(a.tangents == b.tangents);
  CHECK(a.indices == b.indices);
  REQUIRE(a.cage_gi->samples.size() == b.cage_gi->samples.size());
  for (std::size_t i = 0; i < a.cage_gi->samples.size(); ++i) {
    CHECK(a.cage_gi->samples[i].position == b.cage_gi->samples[i].position);
    CHECK(a.cage_gi->samples[i].area == b.cage_gi->samples[i].area);
  }
  CHECK(a.cage_gi->to_render_vertices.weights == b.cage_gi->to_render_vertices.weights);
  // And it did move.
  CHECK(a.positions != first.primitives[0].positions);
}

// Shared helpers of tests/scenes.
#pragma once

#include <functional>
#include <string>

#include "scenes/gltf_loader.h"

#include "core/error.h"

namespace pbgi::scenes::test {

// The InputError message fn throws, or "" when it throws none.
inline std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A one-triangle glTF whose buffer is a data URI; extra_top_level (e.g. "\"materials\":[...],") is
// inserted into the top-level object.
// (0,0,0), (1,0,0), (0,1,0) as little-endian floats.
inline constexpr const char* kTrianglePositions = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";

inline std::string triangle_gltf(const std::string& positions_b64 = kTrianglePositions,
                                 const std::string& extra_top_level = "") {
  return std::string("{\"asset\":{\"version\":\"2.0\"},") + extra_top_level +
         "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
         "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
         "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
         "\"min\":[0,0,0],\"max\":[1,1,0]}],"
         "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
         "\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64," +
         positions_b64 + "\"}]}";
}

// The first material of a one-triangle file `file` whose materials array is `materials`.
inline Material load_first_material(const std::string& materials, const std::string& file) {
  const std::string text = triangle_gltf(kTrianglePositions, "\"materials\":[" + materials + "],");
  return load_gltf_text(text, file, "", [](const std::string&) {}).materials.at(0);
}

}  // namespace pbgi::scenes::test

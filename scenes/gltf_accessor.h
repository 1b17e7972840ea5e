// Reading glTF accessors into plain arrays, with every bound checked.
//
// Each reader throws InputError naming the file and the element ("accessors[4]") when the
// accessor, its buffer view or its buffer is inconsistent: out-of-range offsets, a stride too
// small for the element, a component type the attribute does not allow, a sparse index out of
// range, or non-finite float values. Accessors without a bufferView read as zeros, and sparse
// accessors have their listed elements substituted (glTF 2.0 spec 3.6.2.3).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "core/math.h"

namespace pbgi::scenes {

// Floats with `components` values per element (2, 3 or 4); normalised integer types are
// converted as the glTF spec says (e.g. unsigned byte / 255, signed short max(c / 32767, -1)).
std::vector<float> read_float_accessor(const tinygltf::Model& model, int accessor_index, int components,
                                       const std::string& file);
// Unsigned integers with `components` values per element (indices, JOINTS_n).
std::vector<std::uint32_t> read_uint_accessor(const tinygltf::Model& model, int accessor_index, int components,
                                              const std::string& file);
// Unsigned integer indices (unsigned byte, short or int scalar accessors).
std::vector<std::uint32_t> read_index_accessor(const tinygltf::Model& model, int accessor_index,
                                               const std::string& file);

std::vector<vec2> to_vec2(const std::vector<float>& values);
std::vector<vec3> to_vec3(const std::vector<float>& values);
std::vector<vec4> to_vec4(const std::vector<float>& values);

}  // namespace pbgi::scenes

#include "scenes/gltf_accessor.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/memory_budget.h"

namespace pbgi::scenes {
namespace {

std::string element(int accessor_index) { return "accessors[" + std::to_string(accessor_index) + "]"; }

template <typename T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

// One component as a double: exact for every glTF component type. With `normalize`, integer
// types are mapped as glTF 2.0 spec 3.11 says (e.g. unsigned byte c / 255, signed max(c / 127, -1)).
double component(const unsigned char* p, int type, bool normalize) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalize ? load<std::uint8_t>(p) / 255.0 : load<std::uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: return normalize ? std::max(load<std::int8_t>(p) / 127.0, -1.0) : load<std::int8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return normalize ? load<std::uint16_t>(p) / 65535.0 : load<std::uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_SHORT: return normalize ? std::max(load<std::int16_t>(p) / 32767.0, -1.0) : load<std::int16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<std::uint32_t>(p);
    default: return 0;
  }
}

// The bytes of `count` elements of `element_size` bytes at `stride` in a buffer view, checked.
const unsigned char* view_bytes(const tinygltf::Model& model, int view_index, std::size_t offset, std::size_t count,
                                std::size_t element_size, std::size_t& stride, const std::function<void(const std::string&)>& fail) {
  if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size())) fail("bufferView index is out of range");
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  std::string name = "bufferViews[" + std::to_string(view_index) + "]";
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) fail(name + " names a buffer that does not exist");
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
    fail(name + " runs past the end of its buffer (" + std::to_string(buffer.data.size()) + " bytes)");
  if (stride == 0) stride = view.byteStride ? view.byteStride : element_size;
  if (stride < element_size) fail("byteStride is smaller than one element");
  if (count == 0) return buffer.data.data() + view.byteOffset;
  std::size_t needed = offset + (count - 1) * stride + element_size;
  if (needed > view.byteLength)
    fail("needs " + std::to_string(needed) + " bytes but " + name + " has " + std::to_string(view.byteLength));
  return buffer.data.data() + view.byteOffset + offset;
}

// All components of an accessor as doubles, sparse substitution applied (spec 3.6.2.3).
std::vector<double> read_values(const tinygltf::Model& model, int accessor_index, bool normalize, const std::string& file) {
  auto fail = [&](const std::string& why) { throw InputError(file + ": " + element(accessor_index) + ": " + why); };
  if (accessor_index < 0 || accessor_index >= static_cast<int>(model.accessors.size()))
    throw InputError(file + ": accessor index " + std::to_string(accessor_index) + " is out of range");
  const tinygltf::Accessor& accessor = model.accessors[accessor_index];
  int type = accessor.componentType;
  int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(type));
  int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
  if (size <= 0 || components <= 0) fail("unknown component type or element type");
  if (accessor.count > (1u << 28)) fail("count " + std::to_string(accessor.count) + " is absurdly large");
  // The values as doubles here, then as the caller's floats or integers.
  memory::require(static_cast<std::uint64_t>(accessor.count) * components * (sizeof(double) + sizeof(float)),
                  file + ": " + element(accessor_index) + ": " + std::to_string(accessor.count) + " elements");
  std::size_t element_size = static_cast<std::size_t>(size) * components;
  std::vector<double> out(accessor.count * components, 0.0);
  // Matrix columns are 4-byte aligned (spec 3.6.2.4); only mat2/mat3 of 1- or 2-byte types differ.
  if (accessor.type == TINYGLTF_TYPE_MAT2 || accessor.type == TINYGLTF_TYPE_MAT3)
    if (size < 4) fail("matrices of byte or short components are not supported");

  // Dense part: zeros when there is no bufferView.
  if (accessor.bufferView >= 0 && accessor.count > 0) {
    std::size_t stride = 0;
    const unsigned char* data = view_bytes(model, accessor.bufferView, accessor.byteOffset, accessor.count, element_size, stride, fail);
    for (std::size_t i = 0; i < accessor.count; ++i)
      for (int c = 0; c < components; ++c) out[i * components + c] = component(data + i * stride + c * size, type, normalize);
  }
  // Sparse part: replace the listed elements.
  if (accessor.sparse.isSparse) {
    std::size_t n = static_cast<std::size_t>(std::max(accessor.sparse.count, 0));
    int index_type = accessor.sparse.indices.componentType;
    int index_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(index_type));
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail("sparse indices must be unsigned bytes, shorts or ints");
    std::size_t index_stride = static_cast<std::size_t>(index_size), value_stride = element_size;
    const unsigned char* indices = view_bytes(model, accessor.sparse.indices.bufferView, accessor.sparse.indices.byteOffset,
                                              n, index_stride, index_stride, fail);
    const unsigned char* values = view_bytes(model, accessor.sparse.values.bufferView, accessor.sparse.values.byteOffset,
                                             n, element_size, value_stride, fail);
    for (std::size_t s = 0; s < n; ++s) {
      double target = component(indices + s * index_size, index_type, false);
      if (target >= static_cast<double>(accessor.count))
        fail("sparse index " + std::to_string(static_cast<long long>(target)) + " is out of range");
      std::size_t t = static_cast<std::size_t>(target);
      for (int c = 0; c < components; ++c)
        out[t * components + c] = component(values + s * element_size + c * size, type, normalize);
    }
  }
  return out;
}

void check_components(const tinygltf::Model& model, int accessor_index, int components, const std::string& file) {
  if (accessor_index < 0 || accessor_index >= static_cast<int>(model.accessors.size()))
    throw InputError(file + ": accessor index " + std::to_string(accessor_index) + " is out of range");
  int have = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(model.accessors[accessor_index].type));
  if (have != components)
    throw InputError(file + ": " + element(accessor_index) + ": expected " + std::to_string(components) +
                     " components per element, found " + std::to_string(have));
}

}  // namespace

std::vector<float> read_float_accessor(const tinygltf::Model& model, int accessor_index, int components,
                                       const std::string& file) {
  check_components(model, accessor_index, components, file);
  const tinygltf::Accessor& accessor = model.accessors[accessor_index];
  if (accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !accessor.normalized)
    throw InputError(file + ": " + element(accessor_index) + ": integer components must be normalized here");
  std::vector<double> values = read_values(model, accessor_index, true, file);
  std::vector<float> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    out[i] = static_cast<float>(values[i]);
    if (!std::isfinite(out[i]))
      throw InputError(file + ": " + element(accessor_index) + ": element " + std::to_string(i / components) +
                       " is not a finite number");
  }
  return out;
}

std::vector<std::uint32_t> read_uint_accessor(const tinygltf::Model& model, int accessor_index, int components,
                                              const std::string& file) {
  check_components(model, accessor_index, components, file);
  int type = model.accessors[accessor_index].componentType;
  if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    throw InputError(file + ": " + element(accessor_index) + ": must have unsigned byte, short or int components");
  std::vector<double> values = read_values(model, accessor_index, false, file);
  std::vector<std::uint32_t> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = static_cast<std::uint32_t>(values[i]);
  return out;
}

std::vector<std::uint32_t> read_index_accessor(const tinygltf::Model& model, int accessor_index,
                                               const std::string& file) {
  return read_uint_accessor(model, accessor_index, 1, file);
}

std::vector<vec2> to_vec2(const std::vector<float>& v) {
  std::vector<vec2> out(v.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = vec2(v[2 * i], v[2 * i + 1]);
  return out;
}

std::vector<vec3> to_vec3(const std::vector<float>& v) {
  std::vector<vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return out;
}

std::vector<vec4> to_vec4(const std::vector<float>& v) {
  std::vector<vec4> out(v.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = vec4(v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]);
  return out;
}

}  // namespace pbgi::scenes

#include "scenes/gltf_accessor.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"

namespace pbgi::scenes {
namespace {

std::string element(int accessor_index) { return "accessors[" + std::to_string(accessor_index) + "]"; }

// Locates an accessor's bytes and checks that count elements of element_size at stride fit.
struct AccessorBytes {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
};

AccessorBytes locate(const tinygltf::Model& model, int accessor_index, const std::string& file) {
  auto fail = [&](const std::string& why) { throw InputError(file + ": " + element(accessor_index) + ": " + why); };
  if (accessor_index < 0 || accessor_index >= static_cast<int>(model.accessors.size()))
    throw InputError(file + ": accessor index " + std::to_string(accessor_index) + " is out of range");
  const tinygltf::Accessor& accessor = model.accessors[accessor_index];
  if (accessor.sparse.isSparse) fail("sparse accessors are not supported yet");
  int component_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
  int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
  if (component_size <= 0 || components <= 0) fail("unknown component type or element type");
  std::size_t element_size = static_cast<std::size_t>(component_size) * components;
  AccessorBytes bytes;
  bytes.count = accessor.count;
  if (accessor.count == 0) return bytes;
  if (accessor.bufferView < 0) fail("has no bufferView (all-zero accessors are not supported)");
  if (accessor.bufferView >= static_cast<int>(model.bufferViews.size())) fail("bufferView index is out of range");
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    fail("bufferViews[" + std::to_string(accessor.bufferView) + "] names a buffer that does not exist");
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  bytes.stride = view.byteStride ? view.byteStride : element_size;
  if (bytes.stride < element_size) fail("byteStride is smaller than one element");
  std::size_t needed = accessor.byteOffset + (accessor.count - 1) * bytes.stride + element_size;
  if (view.byteOffset + view.byteLength > buffer.data.size())
    fail("bufferViews[" + std::to_string(accessor.bufferView) + "] runs past the end of its buffer (" +
         std::to_string(buffer.data.size()) + " bytes)");
  if (needed > view.byteLength)
    fail("needs " + std::to_string(needed) + " bytes but its bufferView has " + std::to_string(view.byteLength));
  bytes.data = buffer.data.data() + view.byteOffset + accessor.byteOffset;
  return bytes;
}

template <typename T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

}  // namespace

std::vector<float> read_float_accessor(const tinygltf::Model& model, int accessor_index, int components,
                                       const std::string& file) {
  AccessorBytes bytes = locate(model, accessor_index, file);
  const tinygltf::Accessor& accessor = model.accessors[accessor_index];
  auto fail = [&](const std::string& why) { throw InputError(file + ": " + element(accessor_index) + ": " + why); };
  if (tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type)) != components)
    fail("expected " + std::to_string(components) + " components per element");
  std::vector<float> out(bytes.count * components);
  int type = accessor.componentType;
  bool normalized = accessor.normalized;
  if (type != TINYGLTF_COMPONENT_TYPE_FLOAT && !normalized) fail("integer components must be normalized here");
  int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(type));
  for (std::size_t i = 0; i < bytes.count; ++i) {
    const unsigned char* element_bytes = bytes.data + i * bytes.stride;
    for (int c = 0; c < components; ++c) {
      const unsigned char* p = element_bytes + c * size;
      float v = 0;
      // glTF 2.0 spec, "Animations"/"Meshes": normalised integer to float conversions.
      switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: v = load<float>(p); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = load<std::uint8_t>(p) / 255.0f; break;
        case TINYGLTF_COMPONENT_TYPE_BYTE: v = std::max(load<std::int8_t>(p) / 127.0f, -1.0f); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: v = load<std::uint16_t>(p) / 65535.0f; break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: v = std::max(load<std::int16_t>(p) / 32767.0f, -1.0f); break;
        default: fail("component type " + std::to_string(type) + " is not allowed for this attribute");
      }
      if (!std::isfinite(v)) fail("element " + std::to_string(i) + " is not a finite number");
      out[i * components + c] = v;
    }
  }
  return out;
}

std::vector<std::uint32_t> read_index_accessor(const tinygltf::Model& model, int accessor_index,
                                               const std::string& file) {
  AccessorBytes bytes = locate(model, accessor_index, file);
  const tinygltf::Accessor& accessor = model.accessors[accessor_index];
  auto fail = [&](const std::string& why) { throw InputError(file + ": " + element(accessor_index) + ": " + why); };
  if (accessor.type != TINYGLTF_TYPE_SCALAR) fail("indices must be scalars");
  std::vector<std::uint32_t> out(bytes.count);
  for (std::size_t i = 0; i < bytes.count; ++i) {
    const unsigned char* p = bytes.data + i * bytes.stride;
    switch (accessor.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out[i] = load<std::uint8_t>(p); break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: out[i] = load<std::uint16_t>(p); break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: out[i] = load<std::uint32_t>(p); break;
      default: fail("index component type must be an unsigned byte, short or int");
    }
  }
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

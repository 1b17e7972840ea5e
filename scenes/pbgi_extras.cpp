#include "scenes/pbgi_extras.h"

#include <cmath>

#include "core/error.h"

namespace pbgi::scenes {

namespace {

void read_flag(const tinygltf::Value& extras, const char* name, bool& flag, const std::string& where) {
  if (!extras.Has(name)) return;
  const tinygltf::Value& v = extras.Get(name);
  if (!v.IsBool()) throw InputError(where + ": extras." + name + " must be true or false");
  flag = v.Get<bool>();
}

}  // namespace

void read_pbgi_extras(const tinygltf::Material& source, Material& material, const std::string& where) {
  const tinygltf::Value& extras = source.extras;
  if (!extras.IsObject()) return;
  read_flag(extras, "pbgi_per_pixel", material.per_pixel_gi, where);
  read_flag(extras, "pbgi_per_pixel_source", material.per_pixel_source, where);
  if (extras.Has("pbgi_proxy_ratio")) {
    const tinygltf::Value& v = extras.Get("pbgi_proxy_ratio");
    const double ratio = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
    if (!(ratio > 0.0 && ratio <= 1.0))
      throw InputError(where + ": extras.pbgi_proxy_ratio must be a number in (0, 1]");
    material.proxy_ratio = static_cast<float>(ratio);
  }
  if (extras.Has("pbgi_shadow_intensity")) {
    const tinygltf::Value& v = extras.Get("pbgi_shadow_intensity");
    const double s = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
    if (!(s >= 0.0 && s <= 4.0)) throw InputError(where + ": extras.pbgi_shadow_intensity must be a number in [0, 4]");
    material.shadow_intensity = static_cast<float>(s);
  }
  if (extras.Has("pbgi_reflection_colour")) {
    const tinygltf::Value& v = extras.Get("pbgi_reflection_colour");
    const std::string message = where + ": extras.pbgi_reflection_colour must be three numbers in [0, 1]";
    if (!v.IsArray() || v.ArrayLen() != 3) throw InputError(message);
    vec3 colour;
    for (int c = 0; c < 3; ++c) {
      const tinygltf::Value& e = v.Get(c);
      const double x = e.IsNumber() ? e.GetNumberAsDouble() : -1.0;
      if (!(x >= 0.0 && x <= 1.0)) throw InputError(message);
      colour[c] = static_cast<float>(x);
    }
    material.reflection_colour = colour;
  }
}

int read_proxy_mesh(const tinygltf::Value& primitive_extras, std::size_t own_mesh, std::size_t mesh_count,
                    const std::string& where) {
  if (!primitive_extras.IsObject() || !primitive_extras.Has("pbgi_proxy_mesh")) return -1;
  const tinygltf::Value& v = primitive_extras.Get("pbgi_proxy_mesh");
  const std::string at = where + ": extras.pbgi_proxy_mesh";
  if (!v.IsInt()) throw InputError(at + " must be a mesh index");
  const int mesh = v.Get<int>();
  if (mesh < 0 || static_cast<std::size_t>(mesh) >= mesh_count)
    throw InputError(at + ": mesh " + std::to_string(mesh) + " does not exist (the file has " +
                     std::to_string(mesh_count) + " meshes)");
  if (static_cast<std::size_t>(mesh) == own_mesh) throw InputError(at + " names the primitive's own mesh");
  return mesh;
}

}  // namespace pbgi::scenes

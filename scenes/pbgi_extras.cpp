#include "scenes/pbgi_extras.h"

#include <cmath>

#include "core/error.h"

namespace pbgi::scenes {

void read_pbgi_extras(const tinygltf::Material& source, Material& material, const std::string& where) {
  const tinygltf::Value& extras = source.extras;
  if (!extras.IsObject()) return;
  if (extras.Has("pbgi_per_pixel")) {
    const tinygltf::Value& v = extras.Get("pbgi_per_pixel");
    if (!v.IsBool()) throw InputError(where + ": extras.pbgi_per_pixel must be true or false");
    material.per_pixel_gi = v.Get<bool>();
  }
  if (extras.Has("pbgi_proxy_ratio")) {
    const tinygltf::Value& v = extras.Get("pbgi_proxy_ratio");
    const double ratio = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
    if (!(ratio > 0.0 && ratio <= 1.0))
      throw InputError(where + ": extras.pbgi_proxy_ratio must be a number in (0, 1]");
    material.proxy_ratio = static_cast<float>(ratio);
  }
}

}  // namespace pbgi::scenes

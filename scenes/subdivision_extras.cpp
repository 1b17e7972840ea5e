// Reading pbgi_subdivision from glTF mesh extras (see scenes/subdivision_extras.h).
#include "scenes/subdivision_extras.h"

#include <cmath>
#include <tiny_gltf.h>

#include "core/error.h"

namespace pbgi::scenes {

std::optional<SubdivisionMark> read_subdivision_mark(const tinygltf::Value& extras, const std::string& where) {
  if (!extras.IsObject() || !extras.Has("pbgi_subdivision")) return std::nullopt;
  const std::string at = where + ".extras.pbgi_subdivision";
  const tinygltf::Value& value = extras.Get("pbgi_subdivision");
  if (!value.IsObject()) throw InputError(at + ": must be an object like {\"scheme\": \"loop\", \"level\": 2}");
  SubdivisionMark mark;
  for (const std::string& key : value.Keys()) {
    const tinygltf::Value& field = value.Get(key);
    if (key == "scheme") {
      if (!field.IsString() || (field.Get<std::string>() != "catmark" && field.Get<std::string>() != "loop" &&
                                field.Get<std::string>() != "bilinear"))
        throw InputError(at + ".scheme: must be \"catmark\", \"loop\" or \"bilinear\"");
      mark.scheme = field.Get<std::string>();
    } else if (key == "level") {
      const double level = field.IsNumber() ? field.GetNumberAsDouble() : -1.0;
      if (!(level >= 0.0 && level <= kMaxSubdivisionMarkLevel && std::floor(level) == level))
        throw InputError(at + ".level: must be an integer from 0 to " + std::to_string(kMaxSubdivisionMarkLevel));
      mark.level = static_cast<int>(level);
    } else {
      throw InputError(at + ": unknown key '" + key + "' (known: scheme, level)");
    }
  }
  return mark;
}

}  // namespace pbgi::scenes

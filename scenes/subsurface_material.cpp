#include "scenes/subsurface_material.h"

#include <algorithm>
#include <cmath>

#include "core/detmath.h"
#include "core/error.h"

namespace pbgi::scenes {
namespace {

constexpr float kMinEta = 1.0f, kMaxEta = 3.0f;  // where the F_dr fit of gi/dipole.h is meant to hold

[[noreturn]] void fail(const std::string& where, const std::string& why) { throw InputError(where + ": " + why); }

double number(const tinygltf::Value& v, const std::string& where, const std::string& key) {
  if (!v.IsNumber()) fail(where, key + " must be a number");
  const double x = v.GetNumberAsDouble();
  if (!std::isfinite(x)) fail(where, key + " must be finite");
  return x;
}

vec3 colour(const tinygltf::Value& v, const std::string& where, const std::string& key) {
  if (!v.IsArray() || v.ArrayLen() != 3) fail(where, key + " must be an array of 3 numbers");
  vec3 out;
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(number(v.Get(c), where, key));
  return out;
}

// Source 1: the documented extras property.
Subsurface from_extras(const tinygltf::Value& p, const std::string& where) {
  const std::string here = where + ": extras.pbgi_subsurface";
  if (!p.IsObject()) fail(here, "must be an object");
  if (!p.Has("mean_free_path") || !p.Has("albedo")) fail(here, "needs mean_free_path and albedo");
  const vec3 mfp = colour(p.Get("mean_free_path"), here, "mean_free_path");
  const vec3 albedo = colour(p.Get("albedo"), here, "albedo");
  float eta = 1.3f;
  if (p.Has("ior")) eta = static_cast<float>(number(p.Get("ior"), here, "ior"));
  for (int c = 0; c < 3; ++c) {
    if (!(mfp[c] > 0.0f) || !std::isfinite(mfp[c])) fail(here, "mean_free_path must be > 0 and finite");
    if (albedo[c] < 0.0f || albedo[c] > 1.0f) fail(here, "albedo must be in [0, 1]");
  }
  if (eta < kMinEta || eta > kMaxEta) fail(here, "ior must be in [1, 3]");
  return subsurface_from_mean_free_path(mfp, albedo, eta);
}

double member_or(const tinygltf::Value& ext, const char* key, double fallback, const std::string& where) {
  return ext.Has(key) ? number(ext.Get(key), where, key) : fallback;
}

// Source 2: diffuse transmission through a volume (see the header for the reading).
std::optional<Subsurface> from_extensions(const tinygltf::Material& m, const std::string& where) {
  auto dt = m.extensions.find("KHR_materials_diffuse_transmission");
  auto volume = m.extensions.find("KHR_materials_volume");
  if (dt == m.extensions.end() || volume == m.extensions.end()) return std::nullopt;
  const std::string dt_where = where + ": KHR_materials_diffuse_transmission";
  if (!(member_or(dt->second, "diffuseTransmissionFactor", 0.0, dt_where) > 0.0)) return std::nullopt;
  const std::string v_where = where + ": KHR_materials_volume";
  if (!volume->second.Has("attenuationDistance")) return std::nullopt;  // the default: infinite, no medium
  const double distance = number(volume->second.Get("attenuationDistance"), v_where, "attenuationDistance");
  if (!(distance > 0.0)) fail(v_where, "attenuationDistance must be > 0");
  vec3 attenuation(1.0f);
  if (volume->second.Has("attenuationColor")) attenuation = colour(volume->second.Get("attenuationColor"), v_where, "attenuationColor");
  vec3 albedo;
  for (int c = 0; c < 3; ++c) {
    if (!(attenuation[c] > 0.0f) || attenuation[c] > 1.0f) fail(v_where, "attenuationColor must be in (0, 1]");
    albedo[c] = std::clamp(static_cast<float>(1.0 + detmath::log(attenuation[c])), 0.0f, 1.0f);
  }
  double eta = 1.5;
  auto ior = m.extensions.find("KHR_materials_ior");
  if (ior != m.extensions.end()) eta = member_or(ior->second, "ior", 1.5, where + ": KHR_materials_ior");
  return subsurface_from_mean_free_path(vec3(static_cast<float>(distance)), albedo,
                                        std::clamp(static_cast<float>(eta), kMinEta, kMaxEta));
}

}  // namespace

Subsurface subsurface_from_mean_free_path(const vec3& mean_free_path, const vec3& albedo, float eta) {
  Subsurface s;
  const vec3 sigma_t_prime = vec3(1.0f) / mean_free_path;
  s.sigma_s_prime = albedo * sigma_t_prime;
  s.sigma_a = (vec3(1.0f) - albedo) * sigma_t_prime;
  s.eta = eta;
  return s;
}

std::optional<Subsurface> read_subsurface(const tinygltf::Material& material, const std::string& where) {
  if (material.extras.IsObject() && material.extras.Has("pbgi_subsurface"))
    return from_extras(material.extras.Get("pbgi_subsurface"), where);
  return from_extensions(material, where);
}

}  // namespace pbgi::scenes

#include "scenes/mtl_material.h"

#include <algorithm>
#include <cmath>

#include "scenes/obj_line.h"

namespace pbgi::scenes {
namespace {

// "Kd r g b" or "Kd r" (grey), each component finite and >= 0.
vec3 colour(const ObjLine& line) {
  const std::string& key = line.words[0];
  if (line.words.size() >= 2 && (line.words[1] == "spectral" || line.words[1] == "xyz"))
    line.fail(key + " " + line.words[1] + " is not supported (give r g b)");
  if (line.words.size() != 2 && line.words.size() != 4) line.fail(key + " needs 1 or 3 numbers (" + key + " r g b)");
  vec3 c;
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = line.words.size() == 2 ? 1 : 1 + static_cast<std::size_t>(k);
    c[k] = static_cast<float>(line.number_at<double>(i, (key + " component").c_str()));
    if (c[k] < 0.0f) line.fail(key + " component '" + line.words[i] + "' is negative");
  }
  return c;
}

// "Ns n", "d a", ...: one finite number >= 0, and <= 1 for a fraction.
float scalar(const ObjLine& line, bool fraction) {
  const std::string& key = line.words[0];
  if (line.words.size() != 2) line.fail(key + " needs one number");
  const float v = static_cast<float>(line.number_at<double>(1, (key + " value").c_str()));
  if (v < 0.0f || (fraction && v > 1.0f))
    line.fail(key + " " + line.words[1] + " is out of range (" + (fraction ? "0 to 1" : "at least 0") + ")");
  return v;
}

}  // namespace

std::vector<MtlValues> scan_mtl(const std::string& text, const std::string& name) {
  std::vector<MtlValues> out;
  const std::vector<std::string> lines = obj_lines(text);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const ObjLine line{name, static_cast<int>(l) + 1, obj_words(lines[l])};
    if (line.words.empty()) continue;
    const std::string& key = line.words[0];
    if (key == "newmtl") {
      if (line.words.size() < 2) line.fail("newmtl needs a name");
      out.push_back({});
      out.back().name = line.words[1];
      out.back().line = line.number;
      continue;
    }
    if (out.empty()) continue;
    MtlValues& m = out.back();
    if (key == "Kd") m.kd = colour(line);
    else if (key == "Ks") m.ks = colour(line);
    else if (key == "Ke") m.ke = colour(line);
    else if (key == "Ns") m.ns = scalar(line, false);
    else if (key == "d") m.d = scalar(line, true);
    else if (key == "Tr") m.tr = scalar(line, true);
    else if (key == "illum") m.illum = line.number_at<int>(1, "illum model");
    else if (key == "map_Kd") m.map_kd_line = line.number;
    else if (key == "map_d") m.map_d_line = line.number;
  }
  return out;
}

Material default_obj_material(bool single_sided) {
  Material m = plain_material("OBJ default material", vec3(0.8f), 0.0f, 1.0f);
  m.phong = PhongLobe{vec3(0.0f), 1.0f};
  m.double_sided = !single_sided;
  return m;
}

Material mtl_material(const MtlValues& v, bool single_sided) {
  Material m = default_obj_material(single_sided);
  m.name = v.name;
  if (v.kd) m.base_colour = *v.kd;
  if (v.ke) m.emission = *v.ke;
  const bool highlight = !v.illum || (*v.illum != 0 && *v.illum != 1);
  m.phong = PhongLobe{highlight && v.ks ? *v.ks : vec3(0.0f), v.ns ? *v.ns : 1.0f};
  // roughness for what reads it instead of the lobe: the inverse of lobe_model's smoothness
  // 2 / roughness^4 - 2, so both describe the same lobe
  m.roughness = std::sqrt(std::sqrt(2.0f / (std::min(m.phong->smoothness, 1.0e4f) + 2.0f)));
  const float opacity = v.d ? *v.d : v.tr ? 1.0f - *v.tr : 1.0f;
  m.base_alpha = opacity;
  if (opacity < 1.0f || v.map_d_line > 0) m.alpha_mode = Material::AlphaMode::Mask;
  return m;
}

TextureImage merge_alpha_mask(const TextureImage* colour, const TextureImage* mask, const std::string& what) {
  PBGI_ASSERT(colour != nullptr || mask != nullptr);
  if (mask == nullptr) return *colour;
  if (colour != nullptr && (colour->width != mask->width || colour->height != mask->height))
    throw InputError(what + ": map_d is " + std::to_string(mask->width) + "x" + std::to_string(mask->height) + ", map_Kd " +
                     std::to_string(colour->width) + "x" + std::to_string(colour->height) +
                     ": pbgi needs the two the same size");
  const std::size_t texels = static_cast<std::size_t>(mask->width) * static_cast<std::size_t>(mask->height);
  bool has_alpha = false;
  for (std::size_t t = 0; t < texels; ++t) has_alpha = has_alpha || mask->rgba[4 * t + 3] != 255;
  TextureImage out;
  out.width = mask->width;
  out.height = mask->height;
  out.rgba = colour != nullptr ? colour->rgba : std::vector<std::uint8_t>(texels * 4, 255);
  for (std::size_t t = 0; t < texels; ++t) out.rgba[4 * t + 3] = mask->rgba[4 * t + (has_alpha ? 3 : 0)];
  return out;
}

}  // namespace pbgi::scenes

// MTL materials as pbgi's materials (docs/obj.md has the table): the strict pass over an .mtl
// file's numbers, and the mapping of one MTL material onto scenes::Material and the talk's
// shading model (scenes/material_model.h).
//
//   Kd r [g b]   base_colour (one number: grey)                         [0.8 grey when absent]
//   map_Kd FILE  base_colour_texture (sRGB), multiplying Kd
//   Ks r [g b]   the talk's specular colour (Material::phong)           [0: no highlight]
//   Ns n         the talk's smoothness, the Phong exponent, capped at 10^4; below 1 the
//                lobe is the diffuse term's: Ks is added to the diffuse colour
//   illum 0|1    no highlight (Ks ignored); other illum models are read as 2 (highlight on)
//   Ke r [g b]   emission (radiance): the material is an emitter
//   d a | Tr t   opacity a (Tr: 1 - t; d wins when both are given): below 1, an alpha mask
//                (Material::AlphaMode::Mask, cutoff 0.5) with base_alpha a
//   map_d FILE   the mask's texture: its alpha, or its red channel when it has no alpha
// Everything else (Ka, Ni, Tf, bump and other maps, texture options but -clamp) is not read.
// Numbers are checked: a malformed or non-finite one, a negative colour or exponent, or d or Tr
// outside [0, 1] is InputError "file.mtl:line: problem".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/math.h"
#include "scenes/scene.h"

namespace pbgi::scenes {

// One newmtl block's values, as the file gives them.
struct MtlValues {
  std::string name;
  int line = 0;  // of its newmtl
  std::optional<vec3> kd, ks, ke;
  std::optional<float> ns, d, tr;
  std::optional<int> illum;
  int map_kd_line = 0, map_d_line = 0;  // 0: no such map
};

// The newmtl blocks of `text` in order (values before the first newmtl are not read, as
// tinyobjloader reads them). `name` stands for the file in messages.
std::vector<MtlValues> scan_mtl(const std::string& text, const std::string& name);

// The material an MTL block maps to, without its textures; double-sided unless `single_sided`.
Material mtl_material(const MtlValues& values, bool single_sided);

// The material of faces without one (no usemtl, an unknown name or a missing .mtl): Kd 0.8 grey,
// no highlight, no emission.
Material default_obj_material(bool single_sided);

// The base colour texture of a material with map_Kd `colour` and/or map_d `mask` (either may be
// null): the colour's texels with the mask's values as alpha. Throws InputError naming `what`
// when both are given and their sizes differ.
TextureImage merge_alpha_mask(const TextureImage* colour, const TextureImage* mask, const std::string& what);

}  // namespace pbgi::scenes

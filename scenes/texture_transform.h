// KHR_texture_transform: an affine map of a texture's uv, uv' = T * R * S * uv.
// Source: https://github.com/KhronosGroup/glTF/tree/main/extensions/2.0/Khronos/KHR_texture_transform
//
// Conventions: uv is glTF's (origin at the image's top-left, v down). S scales by `scale`, T adds
// `offset`, and R rotates the UVs by `rotation` radians counter-clockwise as seen in that
// v-down UV space ("equivalent to a similar rotation of the image clockwise"):
//     u' = cos(r) u + sin(r) v,   v' = -sin(r) u + cos(r) v.
// Note the direction: the GLSL listing in the extension's README, read as column-major GLSL,
// rotates the other way; that listing is a known error (KhronosGroup/glTF issue #1563). The
// matrix here is what the extension's own example ("offset [0, 1], rotation pi/2, scale 0.5
// selects the lower-left quadrant"), its TextureTransformTest sample model, three.js, Babylon.js,
// Blender and CesiumGltf implement; tests/scenes/texture_test.cpp checks the example.
//
// Determinism: cos and sin come from detmath (in double, rounded once to float); apply() is
// bit-identical to (matrix() * vec3(uv, 1)).xy with GLM's evaluation order.
#pragma once

#include "core/detmath.h"
#include "core/math.h"

namespace pbgi::scenes {

struct TextureTransform {
  vec2 offset{0.0f};
  vec2 scale{1.0f};
  float rotation = 0.0f;  // radians
  int tex_coord = -1;     // the extension's texCoord override; -1 = not given

  // T * R * S as a column-major GLM matrix acting on (u, v, 1).
  mat3 matrix() const {
    float c = static_cast<float>(detmath::cos(rotation));
    float s = static_cast<float>(detmath::sin(rotation));
    mat3 m(1.0f);
    m[0] = vec3(c * scale.x, -s * scale.x, 0.0f);
    m[1] = vec3(s * scale.y, c * scale.y, 0.0f);
    m[2] = vec3(offset.x, offset.y, 1.0f);
    return m;
  }

  vec2 apply(vec2 uv) const {
    mat3 m = matrix();
    return vec2(m[0][0] * uv.x + m[1][0] * uv.y + m[2][0], m[0][1] * uv.x + m[1][1] * uv.y + m[2][1]);
  }

  // The uv set a texture reads: the override if given, else the textureInfo's own texCoord.
  int uv_set(int texture_info_tex_coord) const { return tex_coord >= 0 ? tex_coord : texture_info_tex_coord; }

  bool is_identity() const {
    return offset == vec2(0.0f) && scale == vec2(1.0f) && rotation == 0.0f;
  }
};

}  // namespace pbgi::scenes

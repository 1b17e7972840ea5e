// Camera matrices for the rasterizer (raster/rasterizer.h's clip space: Vulkan/D3D-style depth,
// 0 <= z <= w, visible -w <= x, y <= w, y up).
//
// Perspective (glTF spec 3.10.3 with depth mapped to [0, 1]): for view-space (x, y, z) with the
// camera looking along -z, f = 1 / tan(yfov / 2),
//     clip = (f / aspect * x, f * y, A (-z) - B, -z),  A = far / (far - near), B = far near / (far - near);
// with no far plane, A = 1, B = near (depth -> 1 at infinity). The aspect is the image's: a
// camera's own aspectRatio is not used, so the vertical field of view is always kept.
// Orthographic: clip = (x / xmag, y / ymag, (-z - near) / (far - near), 1), xmag rescaled to the
// image's aspect (ymag kept).
// tan comes from core/detmath.h: the projection reaches every pixel.
#pragma once

#include "core/math.h"
#include "scenes/scene.h"

namespace pbgi::shading {

struct Projection {
  mat4 world_to_view{1.0f};
  mat4 view_to_clip{1.0f};
  mat4 world_to_clip{1.0f};
  vec3 eye{0.0f};       // camera position (world)
  vec3 forward{0, 0, -1};  // viewing direction (world)
  bool orthographic = false;
};

Projection make_projection(const scenes::Camera& camera, float aspect);

}  // namespace pbgi::shading

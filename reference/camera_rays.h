// The camera ray through a pixel's centre, for the camera and image size the PBGI renderer
// uses (shading/projection.h, raster/rasterizer.h's window coordinates).
//
// Conventions
//  - Pixel (x, y), row 0 at the top, has its centre at NDC (2 (x + 0.5) / width - 1,
//    1 - 2 (y + 0.5) / height): the point the rasterizer samples. One ray per pixel sample
//    through that centre, not spread over the pixel, so a pixel of the reference holds the same
//    quantity as the PBGI image's: the radiance seen through the pixel's centre (at an edge,
//    one side of it, not a mix).
//  - Perspective: from the eye along camera_to_world's rotation of (x_ndc / P00, y_ndc / P11, -1),
//    P the projection make_projection builds (so the same focal length, from detmath's tan);
//    t is then the view-space depth, and [t_near, t_far] = [znear, zfar or infinity] is the
//    rasterizer's near clip and far plane.
//  - Orthographic: parallel rays along -z from (x_ndc xmag, y_ndc ymag, 0) in view space, xmag
//    rescaled to the image's aspect as make_projection does.
#pragma once

#include "core/math.h"
#include "reference/ray_scene.h"
#include "scenes/scene.h"

namespace pbgi::reference {

class CameraRays {
 public:
  CameraRays(const scenes::Camera& camera, int width, int height);
  Ray through_pixel_centre(int x, int y) const;

 private:
  scenes::Camera camera_;
  int width_, height_;
  mat3 rotation_{1.0f};
  vec3 eye_{0.0f};
  float scale_x_ = 1, scale_y_ = 1;  // NDC to view-space x, y at depth 1 (perspective) or 0 (orthographic)
};

}  // namespace pbgi::reference

#include "reference/camera_rays.h"

#include "shading/projection.h"

namespace pbgi::reference {

CameraRays::CameraRays(const scenes::Camera& camera, int width, int height) : camera_(camera), width_(width), height_(height) {
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const shading::Projection projection = shading::make_projection(camera, aspect);
  // The rasterizer's view transform is the transpose of this rotation (shading/projection.cpp).
  rotation_ = glm::transpose(mat3(projection.world_to_view));
  eye_ = projection.eye;
  scale_x_ = 1.0f / projection.view_to_clip[0][0];
  scale_y_ = 1.0f / projection.view_to_clip[1][1];
}

Ray CameraRays::through_pixel_centre(int x, int y) const {
  const float ndc_x = static_cast<float>(2.0 * (x + 0.5) / width_ - 1.0);
  const float ndc_y = static_cast<float>(1.0 - 2.0 * (y + 0.5) / height_);
  Ray ray;
  ray.t_near = camera_.znear;
  if (camera_.type == scenes::Camera::Type::Orthographic) {
    ray.origin = eye_ + rotation_ * vec3(ndc_x * scale_x_, ndc_y * scale_y_, 0.0f);
    ray.direction = rotation_ * vec3(0.0f, 0.0f, -1.0f);
    ray.t_far = camera_.zfar;
  } else {
    ray.origin = eye_;
    ray.direction = rotation_ * vec3(ndc_x * scale_x_, ndc_y * scale_y_, -1.0f);
    ray.t_far = camera_.zfar > 0.0f ? camera_.zfar : 3.0e38f;
  }
  return ray;
}

}  // namespace pbgi::reference

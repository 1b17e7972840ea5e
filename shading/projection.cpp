#include "shading/projection.h"

#include "core/detmath.h"

namespace pbgi::shading {

Projection make_projection(const scenes::Camera& camera, float aspect) {
  Projection p;
  const mat4& c = camera.camera_to_world;
  p.eye = vec3(c[3]);
  p.forward = -vec3(c[2]);
  // The inverse of a rigid transform: transposed rotation, rotated negated translation.
  mat3 rotation_t = glm::transpose(mat3(c));
  p.world_to_view = mat4(rotation_t);
  p.world_to_view[3] = vec4(-(rotation_t * p.eye), 1.0f);

  mat4 m(0.0f);
  float n = camera.znear, f = camera.zfar;
  if (camera.type == scenes::Camera::Type::Orthographic) {
    p.orthographic = true;
    float ymag = camera.ymag, xmag = camera.ymag * aspect;
    m[0][0] = 1.0f / xmag;
    m[1][1] = 1.0f / ymag;
    m[2][2] = -1.0f / (f - n);
    m[3][2] = -n / (f - n);
    m[3][3] = 1.0f;
  } else {
    float focal = static_cast<float>(1.0 / detmath::tan(0.5 * camera.yfov));
    m[0][0] = focal / aspect;
    m[1][1] = focal;
    float a = f > 0 ? f / (f - n) : 1.0f;
    float b = f > 0 ? f * n / (f - n) : n;
    m[2][2] = -a;   // z_clip = a * (-z) - b
    m[3][2] = -b;
    m[2][3] = -1.0f;  // w_clip = -z
  }
  p.view_to_clip = m;
  p.world_to_clip = m * p.world_to_view;
  return p;
}

}  // namespace pbgi::shading

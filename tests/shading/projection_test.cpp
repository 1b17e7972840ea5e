// Camera matrices: glTF perspective and orthographic cameras mapped to the rasterizer's clip space.
#include "shading/projection.h"

#include <doctest/doctest.h>

#include "core/detmath.h"

using namespace pbgi;

TEST_CASE("Projection: a perspective camera maps its near plane to depth 0 and infinity towards 1") {
  scenes::Camera camera;  // at the origin looking along -z
  camera.yfov = 1.0f;
  camera.znear = 0.5f;
  shading::Projection p = shading::make_projection(camera, 2.0f);
  vec4 on_near = p.world_to_clip * vec4(0, 0, -0.5f, 1);
  CHECK(on_near.z / on_near.w == doctest::Approx(0.0f));
  vec4 far = p.world_to_clip * vec4(0, 0, -1e6f, 1);
  CHECK(far.z / far.w == doctest::Approx(1.0f).epsilon(1e-5));
  // A point on the top edge of the field of view lands on y_ndc = 1; the aspect widens x.
  float t = static_cast<float>(detmath::tan(0.5));
  vec4 top = p.world_to_clip * vec4(0, t * 3.0f, -3.0f, 1);
  CHECK(top.y / top.w == doctest::Approx(1.0f));
  vec4 right = p.world_to_clip * vec4(2.0f * t * 3.0f, 0, -3.0f, 1);
  CHECK(right.x / right.w == doctest::Approx(1.0f));
}

TEST_CASE("Projection: a finite far plane maps to depth 1, orthographic keeps ymag") {
  scenes::Camera camera;
  camera.znear = 1.0f;
  camera.zfar = 10.0f;
  shading::Projection p = shading::make_projection(camera, 1.0f);
  vec4 f = p.world_to_clip * vec4(0, 0, -10.0f, 1);
  CHECK(f.z / f.w == doctest::Approx(1.0f));
  camera.type = scenes::Camera::Type::Orthographic;
  camera.ymag = 2.0f;
  shading::Projection o = shading::make_projection(camera, 1.5f);
  vec4 q = o.world_to_clip * vec4(3.0f, 2.0f, -5.5f, 1);
  CHECK(q.x == doctest::Approx(1.0f));
  CHECK(q.y == doctest::Approx(1.0f));
  CHECK(q.z == doctest::Approx(0.5f));
  CHECK(q.w == 1.0f);
}

TEST_CASE("Projection: the camera transform is inverted exactly for a rotated, translated camera") {
  scenes::Camera camera;
  // The Cornell camera: at (0.278, 0.273, -0.8), turned 180 degrees about y.
  camera.camera_to_world = mat4(vec4(-1, 0, 0, 0), vec4(0, 1, 0, 0), vec4(0, 0, -1, 0), vec4(0.278f, 0.273f, -0.8f, 1));
  shading::Projection p = shading::make_projection(camera, 1.0f);
  vec4 ahead = p.world_to_view * vec4(0.278f, 0.273f, 0.2f, 1);
  CHECK(ahead.x == doctest::Approx(0.0f));
  CHECK(ahead.y == doctest::Approx(0.0f));
  CHECK(ahead.z == doctest::Approx(-1.0f));
  CHECK(p.forward.z == doctest::Approx(1.0f));
}

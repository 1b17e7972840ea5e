// An area light added to any scene (pbgi --area-light): glTF cannot include another file, so to
// light an asset such as NormalTangentMirrorTest by an area light without copying its data,
// the program adds one.
//
// The light is one emitting square (two triangles, a primitive with its own material) facing the
// scene's bounding-box centre c from direction w = normalize(normalize(eye - c) + 0.8 up - 0.3
// right) (the camera's up and right): above the camera, over its left shoulder. With r the
// bounding radius it sits at distance D = 2.5 r from c and has side s = 1.2 r; its radiance
// L = (D^2 + R^2) / R^2 with R^2 = s^2 / pi (the coaxial disk of the same area) gives an
// irradiance of about pi at c, so a white surface facing it shows radiance about 1, like the
// default light (gi/light_samples.h). The bounds are Scene::light_bounds() (an animated scene's
// at time 0, so that the light stays put). It is single-sided: from the camera's side one sees its back,
// which is culled. A scene with empty bounds is left unchanged.
#pragma once

#include "scenes/scene.h"

namespace pbgi::scenes {

void add_area_light(Scene& scene, const Camera& camera);

}  // namespace pbgi::scenes

// Loading glTF 2.0 files (.gltf with external or data-URI buffers, and .glb) into a Scene.
//
// What is read: the default scene (or one chosen by name or index) and its node hierarchy with TRS
// or matrix transforms; every mesh primitive in triangle, strip or fan mode (points and lines are
// skipped with a warning); POSITION, NORMAL (flat normals are computed when absent, as the spec
// asks), TANGENT (when absent, an orthonormal frame is built from the normal); materials' base
// colour, metallic, roughness, emissive factor with KHR_materials_emissive_strength, doubleSided;
// the cameras met in traversal order (the first, or one chosen by name or index: the camera's
// name, else its node's); KHR_lights_punctual lights. Textures are not read yet.
// Every problem throws InputError naming the file and the element ("meshes[3].primitives[0]").
#pragma once

#include <functional>
#include <string>

#include "scenes/scene.h"

namespace pbgi::scenes {

using WarningFn = std::function<void(const std::string&)>;

Scene load_gltf_file(const std::string& path, const WarningFn& warn, const SceneSelection& selection = {});
// `name` is used in messages in place of a file name; `base_dir` resolves relative URIs.
Scene load_gltf_text(const std::string& text, const std::string& name, const std::string& base_dir,
                     const WarningFn& warn, const SceneSelection& selection = {});

}  // namespace pbgi::scenes

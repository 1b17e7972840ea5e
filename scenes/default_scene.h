// Public API (docs/library.md): the built-in Cornell box.
//
// The default scene: the Cornell box of scenes/cornell/, compiled into the program.
#pragma once

#include "scenes/gltf_loader.h"

namespace pbgi::scenes {

// The name used for the embedded scene in messages and summaries.
inline constexpr const char* kDefaultSceneName = "(default) scenes/cornell/cornell_box.gltf";

Scene load_default_scene(const WarningFn& warn, const SceneSelection& selection = {});
GltfAsset load_default_asset(const WarningFn& warn);
// The glTF text itself.
const char* default_scene_gltf();

}  // namespace pbgi::scenes

// Loading a glTF 2.0 file straight into a posed Scene: scenes/gltf_asset.h read and instantiated
// in one call (what a single still frame needs). Sequences read the asset once and instantiate
// it per frame.
#pragma once

#include <string>

#include "scenes/gltf_asset.h"

namespace pbgi::scenes {

Scene load_gltf_file(const std::string& path, const WarningFn& warn, const SceneSelection& selection = {});
// `name` is used in messages in place of a file name; `base_dir` resolves relative URIs.
Scene load_gltf_text(const std::string& text, const std::string& name, const std::string& base_dir,
                     const WarningFn& warn, const SceneSelection& selection = {});

}  // namespace pbgi::scenes

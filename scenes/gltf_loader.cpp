#include "scenes/gltf_loader.h"

namespace pbgi::scenes {

Scene load_gltf_file(const std::string& path, const WarningFn& warn, const SceneSelection& selection) {
  return instantiate(load_gltf_asset_file(path, warn), selection);
}

Scene load_gltf_text(const std::string& text, const std::string& name, const std::string& base_dir,
                     const WarningFn& warn, const SceneSelection& selection) {
  return instantiate(load_gltf_asset_text(text, name, base_dir, warn), selection);
}

}  // namespace pbgi::scenes

// Every glTF file in tests/assets loads, poses and renders: finite pixels, something lit. (But
// the malformed inputs of bad/ and fuzz-regressions/, which must fail: tests/cli/program_test.cpp.)
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "scenes/gltf_asset.h"
#include "shading/renderer.h"

using namespace pbgi;

TEST_CASE("Assets: every glTF file in tests/assets loads and renders") {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(PBGI_ASSETS_DIR)) {
    const std::string top = *std::filesystem::relative(entry.path(), PBGI_ASSETS_DIR).begin();
    if (top == "bad" || top == "fuzz-regressions") continue;
    std::string ext = entry.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  CHECK(files.size() >= 14);
  ThreadPool pool(2);
  for (const auto& file : files) {
    CAPTURE(file);
    std::vector<std::string> warnings;
    scenes::GltfAsset asset = scenes::load_gltf_asset_file(file, [&](const std::string& w) { warnings.push_back(w); });
    scenes::SceneSelection selection;
    selection.time = 0.25f;
    scenes::Scene scene = scenes::instantiate(asset, selection);
    REQUIRE(!scene.primitives.empty());
    scenes::Camera camera = scene.camera ? *scene.camera : scenes::framing_camera(scene.bounds(), 1.0f);
    shading::RenderSettings settings;
    settings.width = 24;
    settings.height = 24;
    settings.target_samples = 400;
    shading::RenderResult r = shading::render(scene, camera, settings, pool);
    bool finite = true, lit = false;
    for (const auto& p : r.image.pixels) {
      finite &= std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      lit |= p.x > 0.01f || p.y > 0.01f || p.z > 0.01f;
    }
    CHECK(finite);
    CHECK_MESSAGE(lit, file);
  }
}

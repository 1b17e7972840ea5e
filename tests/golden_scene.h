// The golden scenes of golden/manifest.txt, and how each is rendered. Shared by
// tests/shading/golden_check (exact comparison with golden/*.png) and
// tests/determinism/render_hash (pixel hashes for the determinism matrix), so both render
// exactly the same thing.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image.h"
#include "core/input_file.h"
#include "core/thread_pool.h"
#include "scenes/area_light.h"
#include "scenes/default_scene.h"
#include "scenes/gltf_loader.h"
#include "scenes/obj_scene.h"
#include "scenes/subdivision/cage_scene.h"
#include "scenes/subdivision/gltf_subdivision.h"
#include "scenes/subdivision/obj_cage.h"
#include "scenes/subdivision/obj_kind.h"
#include "shading/renderer.h"

namespace pbgi::testing {

struct GoldenScene {
  std::string name;
  std::string scene;  // path relative to the project root, or empty for the default scene
  int width = 0, height = 0;
  std::size_t samples = 0;
  float time = 0.0f;  // seconds into the file's first animation (optional sixth column)
  // Options after the time, any of: "no-groups" (--no-groups), "no-per-pixel" (--no-per-pixel),
  // "proxy=R" (--proxy-ratio R), "area-light" (--area-light).
  bool use_groups = true;
  bool per_pixel = true;
  float proxy_ratio = 0.0f;
  bool area_light = false;
};

inline std::vector<GoldenScene> read_golden_manifest(const std::string& source_dir) {
  std::string path = source_dir + "/golden/manifest.txt";
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the golden manifest");
  std::vector<GoldenScene> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    GoldenScene g;
    fields >> g.name >> g.scene >> g.width >> g.height >> g.samples;
    if (!fields) throw InputError(path + ": malformed line: " + line);
    if (!(fields >> g.time)) g.time = 0.0f;
    for (std::string option; fields >> option;) {
      if (option == "no-groups") g.use_groups = false;
      else if (option == "no-per-pixel") g.per_pixel = false;
      else if (option == "area-light") g.area_light = true;
      else if (option.rfind("proxy=", 0) == 0) g.proxy_ratio = std::stof(option.substr(6));
      else throw InputError(path + ": unknown option '" + option + "' in line: " + line);
    }
    g.scene = g.scene == "-" ? "" : source_dir + "/" + g.scene;
    out.push_back(g);
  }
  return out;
}

inline Image render_golden_scene(const GoldenScene& g, unsigned threads) {
  auto quiet = [](const std::string&) {};
  shading::RenderSettings settings;
  settings.width = g.width;
  settings.height = g.height;
  settings.target_samples = g.samples;
  settings.use_groups = g.use_groups;
  settings.per_pixel = g.per_pixel;
  settings.proxy_ratio = g.proxy_ratio;
  ThreadPool pool(threads);
  float aspect = static_cast<float>(g.width) / static_cast<float>(g.height);
  // As the program does: an OBJ subdivision cage, tessellated for its own framing camera, or an
  // OBJ polygon scene, framed by the default camera (scenes/subdivision/obj_kind.h decides).
  if (scenes::subdivision::is_obj_path(g.scene)) {
    const scenes::subdivision::ObjKind kind =
        scenes::subdivision::choose_obj_kind(g.scene, read_text_file(g.scene), std::nullopt, false).kind;
    if (kind == scenes::subdivision::ObjKind::Cage) {
      const scenes::subdivision::CageShot shot = scenes::subdivision::cage_shot(g.scene, aspect, g.height, {}, quiet, &pool);
      return shading::render(shot.scene, shot.camera, settings, pool).image;
    }
    scenes::Scene scene = scenes::load_obj_scene(g.scene, {}, quiet);
    const scenes::Camera camera = scenes::framing_camera(scene.bounds(), aspect);
    if (g.area_light) scenes::add_area_light(scene, camera);
    return shading::render(scene, camera, settings, pool).image;
  }
  scenes::SceneSelection selection;
  selection.time = g.time;
  scenes::Scene scene = g.scene.empty() ? scenes::load_default_scene(quiet, selection)
                                        : scenes::load_gltf_file(g.scene, quiet, selection);
  scenes::subdivision::GltfSubdivision().apply(scene, &pool);  // as the program does: glTF subdivision meshes
  // As the program does: a missing camera frames the scene posed at time 0.
  scenes::Camera camera;
  if (scene.camera) {
    camera = *scene.camera;
  } else {
    scenes::SceneSelection at_zero = selection;
    at_zero.time = 0.0f;
    scenes::Scene rest = g.scene.empty() ? scenes::load_default_scene(quiet, at_zero) : scenes::load_gltf_file(g.scene, quiet, at_zero);
    camera = scenes::framing_camera(rest.bounds(), aspect);
  }
  if (g.area_light) scenes::add_area_light(scene, camera);
  return shading::render(scene, camera, settings, pool).image;
}

}  // namespace pbgi::testing

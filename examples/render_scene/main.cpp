// render_scene: a glTF scene, or the built-in Cornell box, to a PNG or EXR image through the
// pbgi library's public API (docs/library.md): load, pose, solve, shade, write. For a file
// without artist proxies it writes the image `pbgi SCENE --width W --height H -o OUTPUT` writes,
// bit for bit.
//   render_scene OUTPUT.png [SCENE.gltf [WIDTH HEIGHT]]     (SCENE "-": the Cornell box)
#include <cstdio>
#include <exception>
#include <string>

#include "core/error.h"
#include "core/fp_environment.h"
#include "core/image_io.h"
#include "core/thread_pool.h"
#include "scenes/default_scene.h"
#include "scenes/gltf_asset.h"
#include "scenes/subdivision/gltf_subdivision.h"
#include "shading/renderer.h"

namespace {

int image_side(const std::string& text, const char* what) {
  std::size_t end = 0;
  int side = 0;
  try {
    side = std::stoi(text, &end);
  } catch (const std::exception&) {
    end = 0;
  }
  if (end != text.size() || side < 1 || side > 16384)
    throw pbgi::InputError(std::string(what) + " '" + text + "': not a whole number from 1 to 16384");
  return side;
}

void render(int argc, char** argv) {
  const std::string output = argv[1];
  const std::string scene_file = argc > 2 && std::string(argv[2]) != "-" ? argv[2] : "";  // "": the Cornell box
  pbgi::shading::RenderSettings settings;                  // the program's defaults: 512 x 512, 4096 samples
  if (argc > 3) {
    settings.width = image_side(argv[3], "width");
    settings.height = image_side(argv[4], "height");
  }
  pbgi::image_format_for(output);  // an unknown extension fails now, not after the render
  // Images are reproducible only in the floating-point environment they assume.
  const std::string fp_problem = pbgi::floating_point_environment_problem();
  if (!fp_problem.empty()) throw std::runtime_error("floating-point environment: " + fp_problem);

  auto warn = [](const std::string& message) { std::fprintf(stderr, "render_scene: warning: %s\n", message.c_str()); };
  pbgi::ThreadPool pool;  // one thread per hardware thread; any count gives the same image

  // Load: the file is read once, then posed (here at time 0, its default scene and animation)
  const pbgi::scenes::GltfAsset asset = scene_file.empty() ? pbgi::scenes::load_default_asset(warn)
                                                           : pbgi::scenes::load_gltf_asset_file(scene_file, warn);
  pbgi::scenes::Scene scene = pbgi::scenes::instantiate(asset, pbgi::scenes::SceneSelection{});
  // The file's camera, or one framing the posed scene (before its subdivision surfaces are tessellated)
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  const pbgi::scenes::Camera camera = scene.camera ? *scene.camera : pbgi::scenes::framing_camera(scene.bounds(), aspect);
  // Meshes marked as subdivision surfaces become their limit surfaces
  pbgi::scenes::subdivision::GltfSubdivision().apply(scene, &pool);

  // Solve: samples on the surfaces, the irradiance each receives after every bounce
  const pbgi::shading::SolvedScene solved = pbgi::shading::solve_scene(scene, settings, pool);
  // Shade: rasterize the camera's view and shade each pixel from the samples' irradiance
  const pbgi::Image image = pbgi::shading::shade_scene(scene, camera, solved.sampled, solved.irradiance, settings,
                                                       pool, solved.solve_irradiance);
  pbgi::write_image(output, image);
  std::fprintf(stderr, "render_scene: %s -> %s %dx%d samples=%zu iterations=%d residual=%.2e\n", scene.source.c_str(),
               output.c_str(), image.width, image.height, solved.stats.samples, solved.stats.iterations,
               solved.stats.residual);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3 && argc != 5) {
    std::fputs("usage: render_scene OUTPUT.png|OUTPUT.exr [SCENE.gltf|SCENE.glb|- [WIDTH HEIGHT]]\n", stderr);
    return 2;
  }
  try {
    render(argc, argv);
    return 0;
  } catch (const std::exception& e) {  // pbgi::InputError names the file and the problem
    std::fprintf(stderr, "render_scene: error: %s\n", e.what());
    return 1;
  }
}

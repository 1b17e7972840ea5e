// pbgi: render a glTF scene with point-based global illumination to a PNG or EXR file.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "cli/options.h"
#include "core/error.h"
#include "core/fp_environment.h"
#include "core/image_io.h"
#include "core/thread_pool.h"
#include "scenes/default_scene.h"
#include "scenes/gltf_loader.h"
#include "shading/renderer.h"

namespace {

void warn(const std::string& message) { std::fprintf(stderr, "pbgi: warning: %s\n", message.c_str()); }

// Fails before any work is done when the output cannot be written.
void check_output_path(const std::string& path) {
  pbgi::image_format_for(path);
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec))
    throw pbgi::InputError(path + ": cannot write: folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK) != 0)
    throw pbgi::InputError(path + ": cannot write: folder " + parent.string() + " is not writable");
  if (std::filesystem::is_directory(path, ec)) throw pbgi::InputError(path + ": cannot write: it is a folder");
}

int run(int argc, char** argv) {
  pbgi::cli::Options options = pbgi::cli::parse_options(argc, argv);
  if (options.help) {
    std::fputs(pbgi::cli::usage_text().c_str(), stdout);
    return 0;
  }
  check_output_path(options.output);
  std::string fp_problem = pbgi::floating_point_environment_problem();
  if (!fp_problem.empty()) throw std::runtime_error("floating-point environment: " + fp_problem + "; images would not be reproducible");

  pbgi::scenes::SceneSelection selection;
  selection.scene = options.scene_selector;
  selection.camera = options.camera_selector;
  pbgi::scenes::Scene scene = options.scene.empty() ? pbgi::scenes::load_default_scene(warn, selection)
                                                    : pbgi::scenes::load_gltf_file(options.scene, warn, selection);
  if (scene.primitives.empty()) warn(scene.source + ": the scene has no triangles; the image will be black");
  float aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
  pbgi::scenes::Camera camera;
  if (scene.camera) {
    camera = *scene.camera;
  } else {
    camera = pbgi::scenes::framing_camera(scene.bounds(), aspect);
    pbgi::vec3 eye(camera.camera_to_world[3]);
    std::fprintf(stderr, "pbgi: %s has no camera: using a default camera at (%g, %g, %g) looking along -z that frames the scene's bounds\n",
                 scene.source.c_str(), eye.x, eye.y, eye.z);
  }

  pbgi::shading::RenderSettings settings;
  settings.width = options.width;
  settings.height = options.height;
  settings.target_samples = options.samples;
  settings.exposure = options.exposure;
  settings.solve.fixed_iterations = options.iterations;
  settings.solve.max_iterations = options.max_iterations;
  settings.solve.tolerance = options.tolerance;
  settings.solve.damping = options.damping;
  pbgi::ThreadPool pool(options.threads);
  pbgi::shading::RenderResult result = pbgi::shading::render(scene, camera, settings, pool);
  if (result.stats.used_default_light)
    warn(scene.source + ": the scene has no light and no emissive material: lit by the default light (a directional light straight down)");
  pbgi::write_image(options.output, result.image);

  const auto& s = result.stats;
  std::fprintf(stderr,
               "pbgi: %s -> %s %dx%d threads=%u samples=%zu triangles=%zu iterations=%d residual=%.2e "
               "solve=%.3fs raster=%.3fs\n",
               scene.source.c_str(), options.output.c_str(), options.width, options.height, pool.size(), s.samples,
               s.triangles, s.iterations, s.residual, s.solve_seconds, s.raster_seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const pbgi::InputError& e) {
    std::fprintf(stderr, "pbgi: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbgi: error: %s\n", e.what());
    return 1;
  }
}

#include "fuzz/inputs.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "cli/options.h"
#include "cli/sequence.h"
#include "core/error.h"
#include "core/memory_budget.h"
#include "core/thread_pool.h"
#include "scenes/gltf_asset.h"
#include "scenes/obj_scene.h"
#include "scenes/subdivision/gltf_subdivision.h"
#include "scenes/subdivision/obj_cage.h"
#include "scenes/texture.h"
#include "shading/renderer.h"

namespace pbgi::fuzz {

namespace {

std::vector<std::string> given_warnings;

void warn(const std::string& message) { given_warnings.push_back(message); }

// The input as a file of this process (in /dev/shm when it exists, a memory file system), for
// the loaders, which take a path. Relative URIs resolve next to it, where there is nothing else.
const std::string& input_folder() {
  static const std::string dir = [] {
    const std::string d = (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") + std::string("/pbgi-fuzz-") +
                          std::to_string(getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& name = "input.gltf") {
  const std::string path = input_folder() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace

void gltf(const std::uint8_t* data, std::size_t size) {
  given_warnings.clear();
  const std::string path = write_input(data, size);
  const scenes::GltfAsset asset = scenes::load_gltf_asset_file(path, warn);
  memory::require(scenes::asset_bytes(asset), path);
  scenes::instantiate(asset, {});
}

void obj(const std::uint8_t* data, std::size_t size) {
  given_warnings.clear();
  const std::string text(reinterpret_cast<const char*>(data), size);
  // As a cage; then as polygons, the input's folder holding the same bytes as input.mtl, so that
  // an input naming `mtllib input.mtl` is its own material library.
  try {
    scenes::subdivision::parse_obj_cage(text, "input.obj", warn);
  } catch (const InputError& e) {
    check_one_line(e);
  }
  write_input(data, size, "input.mtl");
  scenes::parse_obj_scene(text, "input.obj", input_folder(), {}, warn);
}

void texture(const std::uint8_t* data, std::size_t size) {
  given_warnings.clear();
  const scenes::TextureImage image = scenes::decode_texture(data, size, "input");
  const scenes::Sampler sampler;
  scenes::sample_texture(image, sampler, vec2(0.3f, 0.7f), scenes::ColourSpace::Srgb);
  scenes::box_filter_texture(image, sampler, vec2(-0.5f), vec2(0.75f), scenes::ColourSpace::Srgb);
  scenes::average_texture(image, scenes::ColourSpace::Linear);
}

void options(const std::uint8_t* data, std::size_t size) {
  given_warnings.clear();
  std::vector<std::string> words{"pbgi"};
  std::string word;
  for (std::size_t i = 0; i <= size; ++i) {
    const char c = i < size ? static_cast<char>(data[i]) : ' ';
    if (c == ' ' || c == '\t' || c == '\n') {
      if (!word.empty()) words.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  const cli::Options parsed = cli::parse_options(static_cast<int>(argv.size()), argv.data());
  if (parsed.sequence) cli::frame_output_name(parsed.output, parsed.last_frame);
}

void pipeline(const std::uint8_t* data, std::size_t size) {
  given_warnings.clear();
  static ThreadPool pool(2);
  constexpr int kSide = 8;
  // The program's memory checks (cli/main.cpp): the frame, then the frame and the file.
  const std::uint64_t frame = memory::frame_bytes(kSide, kSide, false);
  memory::set_held(frame);
  const std::string path = write_input(data, size);
  const scenes::GltfAsset asset = scenes::load_gltf_asset_file(path, warn);
  memory::set_held(0);
  memory::require(frame + scenes::asset_bytes(asset), path);
  memory::set_held(frame + scenes::asset_bytes(asset));
  scenes::Scene scene = scenes::instantiate(asset, {});
  scenes::subdivision::GltfSubdivision subdivision;
  subdivision.apply(scene, &pool);
  const scenes::Camera camera = scene.camera ? *scene.camera : scenes::framing_camera(scene.bounds(), 1.0f);
  shading::RenderSettings settings;
  settings.width = settings.height = kSide;
  settings.target_samples = 64;
  settings.solve.fixed_iterations = 1;
  shading::render(scene, camera, settings, pool);
}

void check_one_line(const InputError& e) {
  const std::string message = e.what();
  if (message.empty() || message.find('\n') != std::string::npos) {
    std::fprintf(stderr, "fuzz: an InputError that is not one line: \"%s\"\n", message.c_str());
    std::abort();
  }
}

void run(Input input, const std::uint8_t* data, std::size_t size) {
  if (memory::budget() != kBudget) memory::set_budget(kBudget);
  memory::set_held(0);
  try {
    input(data, size);
  } catch (const InputError& e) {
    check_one_line(e);
  }
}

const std::vector<std::string>& warnings() { return given_warnings; }

Input input_named(const std::string& name) {
  return name == "gltf" ? gltf : name == "obj" ? obj : name == "texture" ? texture : name == "options" ? options
         : name == "pipeline" ? pipeline : nullptr;
}

}  // namespace pbgi::fuzz

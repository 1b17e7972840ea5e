// pbgi: render a glTF scene with point-based global illumination to a PNG or EXR file.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>

#include "cli/batch.h"
#include "cli/compare_command.h"
#include "cli/frame_writer.h"
#include "cli/options.h"
#include "cli/reference_frame.h"
#include "cli/sequence.h"
#include "core/allocator.h"
#include "core/error.h"
#include "core/fp_environment.h"
#include "core/input_file.h"
#include "core/image_io.h"
#include "core/memory_budget.h"
#include "core/thread_pool.h"
#include "gi/proxy_placement.h"
#include "reference/visibility_transfer.h"
#include "scenes/area_light.h"
#include "scenes/default_scene.h"
#include "scenes/gltf_asset.h"
#include "scenes/obj_scene.h"
#include "scenes/subdivision/cage_scene.h"
#include "scenes/subdivision/gltf_subdivision.h"
#include "scenes/subdivision/obj_cage.h"
#include "scenes/subdivision/obj_kind.h"
#include "shading/frame_coherence.h"
#include "shading/renderer.h"
#include "shading/sample_view.h"

namespace {

void warn(const std::string& message) { std::fprintf(stderr, "pbgi: warning: %s\n", message.c_str()); }

// Fail before any work is done when `path` cannot be written in its folder (check_output_path:
// and it names an image format).
void check_writable_path(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec))
    throw pbgi::InputError(path + ": cannot write: folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK) != 0)
    throw pbgi::InputError(path + ": cannot write: folder " + parent.string() + " is not writable");
  if (std::filesystem::is_directory(path, ec)) throw pbgi::InputError(path + ": cannot write: it is a folder");
}

void check_output_path(const std::string& path) {
  pbgi::image_format_for(path);
  check_writable_path(path);
}

std::uint64_t vertex_count(const pbgi::scenes::Scene& scene) {
  std::uint64_t n = 0;
  for (const auto& primitive : scene.primitives) n += primitive.positions.size();
  return n;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The stages of a frame the renderer does not time (docs/command-line.md, "Statistics").
struct FrameTimes {
  double load_seconds = 0;          // reading the scene file: the first frame of a run only
  double pose_seconds = 0;          // posing the scene at the frame's time
  double tessellation_seconds = 0;  // subdivision surfaces into triangles
  double encode_seconds = 0;        // encoding and writing the image
};

// The process's peak resident set so far, in bytes.
long long peak_rss_bytes() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<long long>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

// One JSON line of per-frame statistics (--stats-json).
std::string stats_json_line(int frame, float time, const std::string& output, const pbgi::shading::RenderStats& s,
                            const FrameTimes& t) {
  char line[8192];
  std::snprintf(line, sizeof line,
                "{\"frame\":%d,\"time\":%.6g,\"output\":\"%s\",\"samples\":%zu,\"triangles\":%zu,\"iterations\":%d,"
                "\"residual\":%.6g,\"load_s\":%.6f,\"pose_s\":%.6f,\"tessellation_s\":%.6f,\"placement_s\":%.6f,"
                "\"solve_s\":%.6f,\"gather_s\":%.6f,\"raster_s\":%.6f,\"shade_s\":%.6f,\"encode_s\":%.6f,"
                "\"peak_rss_bytes\":%lld,\"warm\":%s,\"reused_primitives\":%zu}\n",
                frame, time, output.c_str(), s.samples, s.triangles, s.iterations, s.residual, t.load_seconds,
                t.pose_seconds, t.tessellation_seconds, s.placement_seconds, s.solve_seconds, s.gather_seconds,
                s.raster_seconds, s.shade_seconds, t.encode_seconds, peak_rss_bytes(), s.warm_start ? "true" : "false",
                s.reused_primitives);
  return line;
}

// One frame in the chosen --view; with --iteration-images, the same view after every iteration
// too (the last of them is the frame itself, bit for bit).
pbgi::shading::RenderResult render_frame(const pbgi::cli::Options& options, const pbgi::scenes::Scene& scene,
                                         const pbgi::scenes::Camera& camera,
                                         const pbgi::shading::RenderSettings& settings, pbgi::ThreadPool& pool,
                                         pbgi::shading::FrameCoherence* coherence) {
  auto view = [&](const pbgi::gi::SampledScene& sampled, std::span<const pbgi::gi::SampleIrradiance> irradiance,
                  std::span<const pbgi::gi::SampleIrradiance> solved, pbgi::shading::RenderStats* stats) {
    return options.view == pbgi::cli::View::Samples
               ? pbgi::shading::render_sample_view(sampled, irradiance, camera, settings, pool)
               : pbgi::shading::shade_scene(scene, camera, sampled, irradiance, settings, pool, solved, stats);
  };
  pbgi::shading::SceneIterationCallback write_iteration;
  if (!options.iteration_images.empty())
    write_iteration = [&](int iteration, const pbgi::gi::SampledScene& sampled,
                          std::span<const pbgi::gi::SampleIrradiance> irradiance,
                          std::span<const pbgi::gi::SampleIrradiance> solved) {
      pbgi::write_image(pbgi::cli::frame_output_name(options.iteration_images, iteration), view(sampled, irradiance, solved, nullptr));
    };
  pbgi::shading::SolvedScene solved = pbgi::shading::solve_scene(scene, settings, pool, write_iteration, coherence);
  pbgi::shading::RenderResult result;
  result.stats = solved.stats;
  const auto start = std::chrono::steady_clock::now();
  result.image = view(solved.sampled, solved.irradiance, solved.solve_irradiance, &result.stats);
  result.stats.raster_seconds = seconds_since(start);
  result.stats.triangles = pbgi::shading::rendered_triangles(solved.sampled);
  return result;
}

// The tessellated cage and its framing camera, as the --subdiv-* options ask.
pbgi::scenes::subdivision::CageShot cage_shot(const pbgi::cli::Options& options, const std::string& why, float aspect,
                                              pbgi::ThreadPool& pool) {
  pbgi::scenes::subdivision::CageSceneOptions cage_options;
  pbgi::scenes::subdivision::Scheme scheme;
  if (pbgi::scenes::subdivision::parse_scheme(options.subdiv_scheme, scheme)) cage_options.scheme = scheme;
  cage_options.uniform_rate = options.subdiv_rate;
  cage_options.adaptive.pixels_per_segment = options.subdiv_pixels;
  cage_options.single_sided = options.single_sided;
  pbgi::scenes::subdivision::CageShot shot = pbgi::scenes::subdivision::cage_shot(options.scene, aspect, options.height, cage_options, warn, &pool);
  if (!options.quiet) {
    const pbgi::vec3 eye(shot.camera.camera_to_world[3]);
    std::fprintf(stderr, "pbgi: %s is a subdivision cage (%s; --obj-as polygons reads its faces as they are): %zu limit-surface triangles, seen by a default three-quarter camera at (%g, %g, %g), +z up, that frames the cage\n",
                 options.scene.c_str(), why.c_str(), shot.scene.triangle_count(), eye.x, eye.y, eye.z);
  }
  return shot;
}

// An OBJ file read as the command line asks (scenes/subdivision/obj_kind.h): a tessellated cage
// into `cage`, or polygons with their materials into `polygons`.
void read_obj(const pbgi::cli::Options& options, float aspect, pbgi::ThreadPool& pool,
              std::optional<pbgi::scenes::subdivision::CageShot>& cage, std::optional<pbgi::scenes::Scene>& polygons) {
  namespace sd = pbgi::scenes::subdivision;
  const std::string text = pbgi::read_text_file(options.scene);
  std::optional<sd::ObjKind> forced;
  sd::ObjKind kind;
  if (sd::parse_obj_kind(options.obj_as, kind)) forced = kind;
  const sd::ObjKindChoice choice = sd::choose_obj_kind(options.scene, text, forced, options.subdiv_given);
  if (choice.kind == sd::ObjKind::Cage) {
    cage = cage_shot(options, choice.reason, aspect, pool);
    return;
  }
  pbgi::scenes::ObjSceneOptions obj_options;
  obj_options.single_sided = options.single_sided;
  polygons = pbgi::scenes::parse_obj_scene(text, options.scene, std::filesystem::path(options.scene).parent_path().string(),
                                           obj_options, warn);
  if (!options.quiet)
    std::fprintf(stderr, "pbgi: %s is a polygon scene (%s; --obj-as cage reads it as a subdivision cage): %zu triangles, %zu materials\n",
                 options.scene.c_str(), choice.reason.c_str(), polygons->triangle_count(), polygons->materials.size());
}

// One render (a still or a sequence), as the command line asks.
void run(const pbgi::cli::Options& options) {
  check_output_path(options.output);
  if (!options.iteration_images.empty()) check_output_path(pbgi::cli::frame_output_name(options.iteration_images, 1));
  if (!options.stats_json.empty()) check_writable_path(options.stats_json);
  std::string fp_problem = pbgi::floating_point_environment_problem();
  if (!fp_problem.empty()) throw std::runtime_error("floating-point environment: " + fp_problem + "; images would not be reproducible");

  // The memory budget (core/memory_budget.h): the frame first, then what the file keeps.
  pbgi::memory::set_budget(options.max_memory);
  pbgi::memory::keep_frame_state(options.coherence >= 0);
  const std::string image_size = std::to_string(options.width) + "x" + std::to_string(options.height) + " image";
  pbgi::memory::require(pbgi::memory::frame_bytes(options.width, options.height, false), "a " + image_size);
  pbgi::memory::set_held(pbgi::memory::frame_bytes(options.width, options.height, false));

  const float aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
  pbgi::ThreadPool pool(options.threads);
  // An OBJ file does not move: a subdivision cage is tessellated once, for its framing camera;
  // a polygon scene is read once.
  std::optional<pbgi::scenes::subdivision::CageShot> cage;
  std::optional<pbgi::scenes::Scene> polygons;
  FrameTimes first_times;  // what the first frame alone pays
  auto start = std::chrono::steady_clock::now();
  const bool obj = pbgi::scenes::subdivision::is_obj_path(options.scene);
  if (!obj && (!options.obj_as.empty() || options.single_sided))
    throw pbgi::InputError(std::string(options.obj_as.empty() ? "--single-sided" : "--obj-as") + ": " +
                           (options.scene.empty() ? std::string("the default scene") : options.scene) +
                           " is not an OBJ file (glTF materials say whether they are double-sided)");
  if (obj) read_obj(options, aspect, pool, cage, polygons);
  (polygons ? first_times.load_seconds : first_times.tessellation_seconds) = seconds_since(start);
  // Read a glTF file once; pose it per frame.
  start = std::chrono::steady_clock::now();
  const pbgi::scenes::GltfAsset asset = obj ? pbgi::scenes::GltfAsset{}
                                        : options.scene.empty() ? pbgi::scenes::load_default_asset(warn)
                                                                : pbgi::scenes::load_gltf_asset_file(options.scene, warn);
  const bool per_pixel_gi = options.per_pixel && std::any_of(asset.materials.begin(), asset.materials.end(),
                                                             [](const pbgi::scenes::Material& m) { return m.per_pixel_gi; });
  const std::uint64_t held = pbgi::memory::frame_bytes(options.width, options.height, per_pixel_gi) + pbgi::scenes::asset_bytes(asset) +
                             (polygons ? pbgi::memory::scene_bytes(vertex_count(*polygons), polygons->triangle_count()) : 0);
  pbgi::memory::set_held(0);
  pbgi::memory::require(held, (options.scene.empty() ? std::string("the default scene") : options.scene) + " and a " + image_size);
  pbgi::memory::set_held(held);
  first_times.load_seconds += seconds_since(start);
  pbgi::scenes::SceneSelection selection;
  selection.scene = options.scene_selector;
  selection.camera = options.camera_selector;
  selection.animation = options.animation_selector;

  pbgi::shading::RenderSettings settings;
  settings.width = options.width;
  settings.height = options.height;
  settings.target_samples = options.samples;
  settings.exposure = options.exposure;
  settings.light_only = options.view == pbgi::cli::View::Irradiance;
  settings.use_groups = options.use_groups;
  settings.per_pixel = options.per_pixel;
  settings.solve.fixed_iterations = options.iterations;
  settings.solve.max_iterations = options.max_iterations;
  settings.solve.tolerance = options.tolerance;
  settings.solve.damping = options.damping;
  settings.solve.row_sum_bound = options.row_sum_bound == "always" ? pbgi::gi::RowSumBound::Always
                                 : options.row_sum_bound == "never" ? pbgi::gi::RowSumBound::Never
                                                                    : pbgi::gi::RowSumBound::WhereDiverging;
  using Solver = pbgi::shading::RenderSettings::Solver;
  settings.solver = options.solver == "brute" ? Solver::brute_force
                    : options.solver == "hierarchy" ? Solver::hierarchy : Solver::automatic;
  if (options.hierarchy_error >= 0.0f) settings.solve.hierarchy.error = options.hierarchy_error;
  // A file that names an artist proxy asks for proxy mode: ratio 1 unless --proxy-ratio says otherwise.
  const bool names_proxy = std::find(asset.proxy_only.begin(), asset.proxy_only.end(), true) != asset.proxy_only.end();
  settings.proxy_ratio = options.proxy_ratio > 0 ? options.proxy_ratio : names_proxy ? 1.0f : 0.0f;
  if (settings.proxy_ratio > 0) {
    // Proxies and up-sampling data from the scene posed at time 0, whatever the frame, kept for
    // every frame: a frame rendered alone equals the same frame of a sequence.
    settings.proxy_cache = std::make_shared<pbgi::gi::ProxyCache>();
    pbgi::scenes::SceneSelection at_zero = selection;
    at_zero.time = 0.0f;
    const pbgi::scenes::Scene rest = cage ? cage->scene : polygons ? *polygons : pbgi::scenes::instantiate(asset, at_zero);
    pbgi::gi::place_proxy_samples(rest, settings.proxy_ratio, {}, pool, settings.proxy_cache.get());
  }

  std::FILE* stats = nullptr;
  if (!options.stats_json.empty()) {
    stats = std::fopen(options.stats_json.c_str(), "a");
    if (!stats) throw pbgi::InputError(options.stats_json + ": cannot open for appending");
  }
  const int first = options.sequence ? options.first_frame : 0;
  const int last = options.sequence ? options.last_frame : 0;
  pbgi::cli::Progress progress(last - first + 1, options.quiet || !options.sequence);
  std::optional<pbgi::scenes::Camera> framing;  // the default camera, fixed for a whole sequence
  // --coherence: one state carried through the frames of this run, in order.
  std::optional<pbgi::shading::FrameCoherence> coherence;
  if (options.coherence >= 0) {
    coherence.emplace();
    coherence->iterations_per_frame = options.coherence;
  }
  pbgi::scenes::subdivision::GltfSubdivision subdivision;
  if (cage) framing = cage->camera;
  // The scene's bounds at time 0, whatever the frame: the default camera frames them, and the
  // lights sized by the scene's extent measure them while an animation moves it
  // (Scene::reference_bounds). Posed once for the whole run.
  std::optional<pbgi::scenes::Bounds> bounds_at_zero;
  auto zero_bounds = [&] {
    if (!bounds_at_zero) {
      pbgi::scenes::SceneSelection at_zero = selection;
      at_zero.time = 0.0f;
      bounds_at_zero = polygons ? polygons->bounds() : pbgi::scenes::instantiate(asset, at_zero).bounds();
    }
    return *bounds_at_zero;
  };
  // Encoding and writing overlap the next frame (cli/frame_writer.h); the summary of a still
  // comes after its image is written.
  pbgi::cli::FrameWriter writer;
  pbgi::shading::RenderStats last_stats;
  std::string last_source;
  std::string reference_summary;  // --reference pathtrace: the still's summary line
  std::uint64_t visibility_rays = 0;  // --transfer visibility: the last frame's rays
  for (int frame = first; frame <= last; ++frame) {
    FrameTimes times = frame == first ? first_times : FrameTimes{};
    selection.time = options.sequence ? static_cast<float>(frame) / options.fps : options.time;
    start = std::chrono::steady_clock::now();
    pbgi::scenes::Scene scene =
        cage ? cage->scene
        : polygons ? *polygons
                   : pbgi::scenes::instantiate(asset, selection,
                                               selection.time == 0.0f ? std::nullopt : std::optional(zero_bounds()));
    if (!cage && selection.time == 0.0f && !bounds_at_zero) bounds_at_zero = scene.bounds();  // (before subdivision)
    times.pose_seconds = seconds_since(start);
    start = std::chrono::steady_clock::now();
    if (!cage) subdivision.apply(scene, &pool);  // glTF subdivision meshes; their topology is cached across frames
    times.tessellation_seconds += seconds_since(start);
    if (frame == first && scene.primitives.empty()) warn(scene.source + ": the scene has no triangles; the image will be black");
    pbgi::scenes::Camera camera;
    if (scene.camera) {
      camera = *scene.camera;
    } else {
      if (!framing) {
        // Framed on the scene at time 0, whatever the frame, so a still and the same frame of a
        // sequence see the same camera.
        framing = pbgi::scenes::framing_camera(zero_bounds(), aspect);
        pbgi::vec3 eye(framing->camera_to_world[3]);
        if (!options.quiet)
          std::fprintf(stderr, "pbgi: %s has no camera: using a default camera at (%g, %g, %g) looking along -z that frames the scene's bounds\n",
                       scene.source.c_str(), eye.x, eye.y, eye.z);
      }
      camera = *framing;
    }
    if (options.area_light) pbgi::scenes::add_area_light(scene, camera);
    if (options.shadow_intensity)  // the default of every material that sets none
      for (pbgi::scenes::Material& m : scene.materials)
        if (!m.shadow_intensity) m.shadow_intensity = *options.shadow_intensity;
    // A key frame starts cold, as the first frame of a run that starts at it would
    if (coherence && options.keyframe_interval > 0 && frame != first && frame % options.keyframe_interval == 0) {
      coherence.emplace();
      coherence->iterations_per_frame = options.coherence;
    }
    pbgi::shading::RenderResult result;
    if (options.path_trace) {
      // --reference pathtrace: the same posed scene and camera, path-traced
      pbgi::cli::ReferenceFrame reference = pbgi::cli::render_reference(options, scene, camera, pool, !options.quiet && !options.sequence);
      result.image = std::move(reference.image);
      result.stats.used_default_light = reference.stats.used_default_light;
      result.stats.triangles = scene.triangle_count();
      reference_summary = pbgi::cli::reference_summary(options, scene.source, reference, pool.size());
    } else {
      // --transfer visibility: rays through this frame's posed scene
      std::shared_ptr<const pbgi::reference::VisibilityTransfer> visibility;
      if (options.visibility_transfer) visibility = std::make_shared<pbgi::reference::VisibilityTransfer>(scene);
      settings.transfer = visibility;
      result = render_frame(options, scene, camera, settings, pool, coherence ? &*coherence : nullptr);
      settings.transfer.reset();
      if (visibility) visibility_rays = visibility->rays();
    }
    if (frame == first && result.stats.used_default_light && !options.quiet)
      warn(scene.source + ": the scene has no light and no emissive material: lit by the default light (a directional light from above and behind the viewer, see gi/light_samples.h)");
    if (frame == first && !options.quiet && !scene.primitives.empty() &&
        std::none_of(result.image.pixels.begin(), result.image.pixels.end(),
                     [](const pbgi::vec3& p) { return p.x > 0.0f || p.y > 0.0f || p.z > 0.0f; }))
      warn(scene.source + ": the image has no lit pixel: the camera may be behind the surfaces or looking away, it may see " +
           "only the backs of single-sided surfaces (culled; OBJ files are double-sided unless --single-sided), or no " +
           "light reaches what it sees (try --view samples)");
    const std::string output = options.sequence ? pbgi::cli::frame_output_name(options.output, frame) : options.output;
    last_stats = result.stats;
    last_source = scene.source;
    writer.submit([&, frame, time = selection.time, output, times, image = std::move(result.image),
                   render_stats = result.stats]() mutable {
      const auto encode_start = std::chrono::steady_clock::now();
      pbgi::write_image(output, image);
      times.encode_seconds = seconds_since(encode_start);
      if (stats) {
        std::fputs(stats_json_line(frame, time, output, render_stats, times).c_str(), stats);
        std::fflush(stats);
      }
      progress.frame_done(frame - first + 1, frame, time, output);
    });
  }
  writer.finish();
  progress.finish();
  if (stats) std::fclose(stats);
  if (!options.sequence && !options.quiet && options.path_trace) {
    std::fputs(reference_summary.c_str(), stderr);
  } else if (!options.sequence && !options.quiet) {
    const auto& s = last_stats;
    const std::string transfer =
        options.visibility_transfer ? " transfer=visibility visibility_rays=" + std::to_string(visibility_rays) : "";
    std::fprintf(stderr,
                 "pbgi: %s -> %s %dx%d threads=%u samples=%zu triangles=%zu iterations=%d residual=%.2e "
                 "bounded=%zu%s%s solve=%.3fs raster=%.3fs\n",
                 last_source.c_str(), options.output.c_str(), options.width, options.height, pool.size(), s.samples,
                 s.triangles, s.iterations, s.residual, s.bounded_rows,
                 s.discarded_iterations > 0 ? (" (after " + std::to_string(s.discarded_iterations) + " unbounded)").c_str() : "",
                 transfer.c_str(), s.solve_seconds, s.raster_seconds);
  }
}

// --batch: every job of the file in this process (cli/batch.h); a job that fails is reported with
// its line and the others still run.
int run_batch(const pbgi::cli::Options& options, int argc, char** argv) {
  std::vector<std::string> common;  // the command line's options besides --batch FILE
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--batch") ++i;
    else common.push_back(argv[i]);
  }
  const std::vector<pbgi::cli::BatchJob> jobs = pbgi::cli::read_batch_file(options.batch);
  int failed = 0;
  for (const auto& job : jobs) {
    try {
      if (!job.error.empty()) throw pbgi::InputError(job.error);
      std::vector<const char*> args{argv[0]};
      for (const auto& a : common) args.push_back(a.c_str());
      for (const auto& a : job.args) args.push_back(a.c_str());
      const pbgi::cli::Options job_options = pbgi::cli::parse_options(static_cast<int>(args.size()), args.data());
      if (!job_options.batch.empty()) throw pbgi::InputError("--batch: a job cannot run another batch file");
      if (job_options.help) throw pbgi::InputError("--help: not a render job");
      run(job_options);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pbgi: error: %s:%d: %s\n", options.batch.c_str(), job.line, e.what());
      ++failed;
    }
  }
  if (failed > 0) {
    std::fprintf(stderr, "pbgi: error: %s: %d of %zu jobs failed\n", options.batch.c_str(), failed, jobs.size());
    return 1;
  }
  return 0;
}

int run(int argc, char** argv) {
  // `pbgi compare A B ...`: a subcommand with its own options and exit statuses.
  if (argc >= 2 && std::string(argv[1]) == "compare") return pbgi::cli::run_compare(argc - 1, argv + 1);
  const pbgi::cli::Options options = pbgi::cli::parse_options(argc, argv);
  if (options.help) {
    std::fputs(pbgi::cli::usage_text().c_str(), stdout);
    return 0;
  }
  if (!options.batch.empty()) return run_batch(options, argc, argv);
  run(options);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  pbgi::keep_freed_memory();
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

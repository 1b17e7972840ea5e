#include "cli/options.h"

#include <charconv>
#include <cstdlib>
#include <limits>

#include "cli/parse_number.h"
#include "cli/sequence.h"
#include "core/error.h"
#include "core/memory_budget.h"

namespace pbgi::cli {
namespace {

View parse_view(const std::string& option, const std::string& text) {
  if (text == "shaded") return View::Shaded;
  if (text == "samples") return View::Samples;
  if (text == "irradiance") return View::Irradiance;
  throw InputError(option + " " + (text.empty() ? "''" : text) + ": must be shaded, samples or irradiance");
}

int parse_coherence(const std::string& option, const std::string& text) {
  if (text == "off") return -1;
  if (text == "warm") return 0;
  int n = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, n);
  if (text.empty() || ec != std::errc() || ptr != end || n < 1 || n > 1000)
    throw InputError(option + " " + (text.empty() ? "''" : text) + ": must be off, warm or an iteration count from 1 to 1000");
  return n;
}

}  // namespace

std::string usage_text() {
  return "usage: pbgi [SCENE.gltf|SCENE.glb|SCENE.obj] [options]\n"
         "       pbgi compare A B [options]  (how far image A is from image B: pbgi compare --help)\n"
         "Renders a glTF 2.0 scene, an OBJ scene with MTL materials or an OBJ subdivision cage with\n"
         "point-based global illumination (Bunnell 2010) on the CPU.\n"
         "With no SCENE, renders the built-in Cornell box.\n"
         "\n"
         "  -o, --output FILE     output image, .png (sRGB, 8-bit) or .exr (linear float) [render.png]\n"
         "  --scene NAME|INDEX    which of the file's scenes to render [the file's default scene]\n"
         "  --camera NAME|INDEX   which camera to render from [the first one met]\n"
         "  --animation NAME|INDEX|none  which animation poses the scene [the first, if any]\n"
         "  --time T              render the scene posed at T seconds [0]\n"
         "  --frames A:B          render frames A..B (inclusive) to numbered files: -o out.png gives\n"
         "                        out_0000.png ...; a pattern like -o shot_%03d.exr sets the numbering\n"
         "  --fps F               frames per second of --frames: frame n is at n / F seconds [24]\n"
         "  --stats-json FILE     append one JSON line of statistics per frame to FILE\n"
         "  --quiet               no progress or summary, only errors\n"
         "  --width N             image width in pixels, 1..16384 [512]\n"
         "  --height N            image height in pixels, 1..16384 [512]\n"
         "  --threads N           worker threads, 1..256; 0 = one per hardware thread [0]\n"
         "  --samples N           target number of PBGI samples, 16..200000 [4096]\n"
         "  --iterations N        run exactly N solver iterations (1 = direct light only) [until converged]\n"
         "  --max-iterations N    cap on iterations when converging [200]\n"
         "  --tolerance X         convergence: largest relative change per iteration [1e-4]\n"
         "  --damping W           Jacobi damping: new = W * gathered + (1 - W) * old, 0 < W <= 1 [1]\n"
         "  --shadow-intensity S  the talk's shadow intensity, 0..4: negative light is -S times the\n"
         "                        light a sample receives, for every material without its own\n"
         "                        (glTF extras pbgi_shadow_intensity, docs/gltf.md) [1]\n"
         "  --row-sum-bound B     bound the solve's absolute row sums (convergence where disks\n"
         "                        nearly touch; darkens what it bounds): always, never, or\n"
         "                        diverging: only if the solve diverges without it [diverging]\n"
         "  --solver S            for the solve and every gather: hierarchy, the cluster-tree solver;\n"
         "                        brute: every receiver gathers from every sample, the reference\n"
         "                        (exact); auto: per stage, brute below 8192^2 receiver-sample\n"
         "                        pairs, else hierarchy [auto]\n"
         "  --hierarchy-error A   largest angle (radians) a cluster may subtend and stand for its\n"
         "                        samples; smaller is slower and closer to brute force [0.45]\n"
         "  --transfer pbgi|visibility  how the samples exchange light: pbgi, negative light instead\n"
         "                        of visibility (the talk); visibility: the same disks and solve with a\n"
         "                        ray cast between every pair of samples (brute force, Embree), to\n"
         "                        measure what negative light costs (docs/reference.md) [pbgi]\n"
         "  --exposure X          multiply the image by X before encoding [1]\n"
         "  --view shaded|samples|irradiance  what the image shows: the shaded scene; every sample as\n"
         "                        a disk coloured by the irradiance it received; or the scene in white\n"
         "                        diffuse showing only the light it receives [shaded]\n"
         "  --iteration-images PATTERN  also write the image after each solver iteration 1..N, numbered\n"
         "                        like --frames (it.png gives it_0001.png ...; or it_%02d.png); costs one\n"
         "                        image per iteration\n"
         "  --subdiv-scheme S     an OBJ cage's scheme: catmark, loop or bilinear [the file's, else catmark]\n"
         "  --subdiv-rate N       cut every cage edge into N segments, 1..64 [adaptive]\n"
         "  --subdiv-pixels P     adaptive: cut cage edges into segments of about P pixels [4]\n"
         "  --obj-as cage|polygons  read an OBJ file as a subdivision cage or as polygons with MTL\n"
         "                        materials [a cage when it has OpenSubdiv tag lines (t ...), is named\n"
         "                        catmark_*, loop_* or bilinear_*, or a --subdiv-* option is given;\n"
         "                        else polygons] (docs/obj.md)\n"
         "  --single-sided        OBJ surfaces are seen, lit and emit from their front only (back faces\n"
         "                        culled) [both sides, as OBJ viewers draw them]\n"
         "  --no-groups           ignore the scene's group dependencies: every sample sees every other\n"
         "  --coherence warm|N|off  with --frames: each frame's solve starts from the last frame's\n"
         "                        result and unchanged primitives keep their samples; warm iterates\n"
         "                        to convergence, N runs exactly N iterations per frame (1: the\n"
         "                        talk's cloth-simulator mode). A frame then depends on the frames\n"
         "                        before it in the run [off: every frame from scratch]\n"
         "  --keyframe-interval K  with --coherence: frames numbered a multiple of K start cold, so\n"
         "                        a run over frames A..B with A a multiple of K renders exactly those\n"
         "                        frames of one long run (for splitting a sequence across machines:\n"
         "                        cli/slurm_render.sh) [0: only the first frame of the run]\n"
         "  --proxy-ratio R       solve GI at the vertices of proxy meshes keeping about R (0.0001..1)\n"
         "                        of each mesh's triangles (meshoptimizer), up-sampled to the\n"
         "                        unrefined render meshes; --samples is then not used [off]\n"
         "  --no-per-pixel        interpolate vertex GI on materials flagged extras.pbgi_per_pixel\n"
         "  --area-light          add an emitting square above the camera facing the scene\n"
         "                        (scenes/area_light.h), e.g. to light an asset that has no light\n"
         "  --reference pathtrace  render a path-traced ground truth of the same posed scene, camera\n"
         "                        and image instead of PBGI: Lambertian surfaces of the PBGI albedo,\n"
         "                        exact visibility, any number of bounces (docs/reference.md)\n"
         "  --spp N               path samples per pixel of --reference, 1..1048576 [64]\n"
         "  --max-memory SIZE     the memory budget, e.g. 512M, 4G, 1.5G or bytes: an input that would\n"
         "                        need more stops with one error before the work [half of physical memory]\n"
         "  --batch FILE          render one job per line of FILE, each line the arguments of one\n"
         "                        command line (after the other options given here); errors name\n"
         "                        the line, and the exit status is 1 if any job failed\n"
         "  -h, --help            show this help\n"
         "\n"
         "The image is bit-identical for any --threads value, and a frame of a sequence is identical to\n"
         "the same frame rendered alone unless --coherence is on. A still ends with one summary line on\n"
         "stderr.\n";
}

Options parse_options(int argc, const char* const* argv) {
  Options o;
  bool have_scene = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(arg + ": needs a value (see --help)");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") o.help = true;
    else if (arg == "-o" || arg == "--output") {
      o.output = value();
      if (o.output.empty()) throw InputError(arg + ": the output path is empty");
    }
    else if (arg == "--scene") o.scene_selector = value();
    else if (arg == "--camera") o.camera_selector = value();
    else if (arg == "--animation") o.animation_selector = value();
    else if (arg == "--time") o.time = parse_number<float>(arg, value(), -1e6f, 1e6f);
    else if (arg == "--frames") {
      FrameRange r = parse_frame_range(arg, value());
      o.sequence = true;
      o.first_frame = r.first;
      o.last_frame = r.last;
    }
    else if (arg == "--fps") o.fps = parse_number<float>(arg, value(), 0.001f, 10000.0f);
    else if (arg == "--stats-json") o.stats_json = value();
    else if (arg == "--quiet") o.quiet = true;
    else if (arg == "--width") o.width = parse_number<int>(arg, value(), 1, kMaxImageSide);
    else if (arg == "--height") o.height = parse_number<int>(arg, value(), 1, kMaxImageSide);
    else if (arg == "--threads") o.threads = parse_number<unsigned>(arg, value(), 0, 256);
    else if (arg == "--samples") o.samples = parse_number<std::size_t>(arg, value(), 16, 200000);
    else if (arg == "--iterations") o.iterations = parse_number<int>(arg, value(), 1, 100000);
    else if (arg == "--max-iterations") o.max_iterations = parse_number<int>(arg, value(), 1, 100000);
    else if (arg == "--tolerance") o.tolerance = parse_number<float>(arg, value(), 1e-9f, 1.0f);
    else if (arg == "--damping") o.damping = parse_number<float>(arg, value(), 0.01f, 1.0f);
    else if (arg == "--shadow-intensity") o.shadow_intensity = parse_number<float>(arg, value(), 0.0f, 4.0f);
    else if (arg == "--row-sum-bound") {
      o.row_sum_bound = value();
      if (o.row_sum_bound != "always" && o.row_sum_bound != "never" && o.row_sum_bound != "diverging")
        throw InputError(arg + " " + o.row_sum_bound + ": must be always, never or diverging");
    } else if (arg == "--solver") {
      o.solver = value();
      if (o.solver != "auto" && o.solver != "hierarchy" && o.solver != "brute")
        throw InputError(arg + " " + o.solver + ": must be auto, hierarchy or brute");
    }
    else if (arg == "--hierarchy-error") o.hierarchy_error = parse_number<float>(arg, value(), 0.0f, 1.0f);
    else if (arg == "--exposure") o.exposure = parse_number<float>(arg, value(), 0.0f, 1e9f);
    else if (arg == "--view") o.view = parse_view(arg, value());
    else if (arg == "--iteration-images") {
      o.iteration_images = value();
      if (o.iteration_images.empty()) throw InputError(arg + ": the pattern is empty");
    }
    else if (arg == "--subdiv-scheme") {
      o.subdiv_scheme = value();
      if (o.subdiv_scheme != "catmark" && o.subdiv_scheme != "loop" && o.subdiv_scheme != "bilinear")
        throw InputError(arg + " " + o.subdiv_scheme + ": must be catmark, loop or bilinear");
      o.subdiv_given = true;
    }
    else if (arg == "--subdiv-rate") o.subdiv_rate = parse_number<int>(arg, value(), 1, 64), o.subdiv_given = true;
    else if (arg == "--subdiv-pixels") o.subdiv_pixels = parse_number<float>(arg, value(), 0.25f, 10000.0f), o.subdiv_given = true;
    else if (arg == "--obj-as") {
      o.obj_as = value();
      if (o.obj_as != "cage" && o.obj_as != "polygons") throw InputError(arg + " " + o.obj_as + ": must be cage or polygons");
    }
    else if (arg == "--single-sided") o.single_sided = true;
    else if (arg == "--no-groups") o.use_groups = false;
    else if (arg == "--coherence") o.coherence = parse_coherence(arg, value());
    else if (arg == "--keyframe-interval") o.keyframe_interval = parse_number<int>(arg, value(), 1, 1000000);
    else if (arg == "--proxy-ratio") o.proxy_ratio = parse_number<float>(arg, value(), 0.0001f, 1.0f);
    else if (arg == "--no-per-pixel") o.per_pixel = false;
    else if (arg == "--area-light") o.area_light = true;
    else if (arg == "--transfer") {
      const std::string kind = value();
      if (kind != "pbgi" && kind != "visibility") throw InputError(arg + " " + (kind.empty() ? "''" : kind) + ": must be pbgi or visibility");
      o.visibility_transfer = kind == "visibility";
    }
    else if (arg == "--reference") {
      const std::string kind = value();
      if (kind != "pathtrace") throw InputError(arg + " " + (kind.empty() ? "''" : kind) + ": must be pathtrace");
      o.path_trace = true;
    }
    else if (arg == "--spp") o.spp = parse_number<int>(arg, value(), 1, kMaxSpp);
    else if (arg == "--max-memory") o.max_memory = memory::parse_size(arg, value());
    else if (arg == "--batch") o.batch = value();
    else if (!arg.empty() && arg[0] == '-') throw InputError(arg + ": unknown option (see --help)");
    else if (have_scene) throw InputError(arg + ": only one scene file can be given (already have " + o.scene + ")");
    else {
      o.scene = arg;
      have_scene = true;
    }
  }
  check_frame_pattern(o.output);
  check_frame_pattern(o.iteration_images);
  if (o.sequence && !o.iteration_images.empty())
    throw InputError("--iteration-images: shows the solve of one still, so it cannot be used with --frames");
  if (o.coherence >= 0 && !o.sequence) throw InputError("--coherence: carries a solve from frame to frame, so it needs --frames");
  if (o.keyframe_interval > 0 && o.coherence < 0)
    throw InputError("--keyframe-interval: restarts --coherence's solve, so it needs --coherence");
  if (o.coherence >= 0 && o.iterations > 0)
    throw InputError("--iterations: cannot be combined with --coherence (--coherence N runs N iterations per frame)");
  if (o.spp > 0 && !o.path_trace) throw InputError("--spp: sets the path tracer's samples, so it needs --reference pathtrace");
  if (o.path_trace && o.view == View::Samples)
    throw InputError("--view samples: shows the PBGI samples, which --reference pathtrace does not place");
  if (o.path_trace && !o.iteration_images.empty())
    throw InputError("--iteration-images: shows the PBGI solve, which --reference pathtrace does not run");
  if (o.path_trace && o.visibility_transfer)
    throw InputError("--transfer visibility: chooses the PBGI solve's transfer, which --reference pathtrace does not run");
  if (o.path_trace && o.coherence >= 0) throw InputError("--coherence: carries the PBGI solve, which --reference pathtrace does not run");
  if (!o.sequence && o.output.find('%') != std::string::npos)
    throw InputError(o.output + ": a numbered output pattern needs --frames");
  if (o.obj_as == "polygons" && o.subdiv_given)
    throw InputError("--obj-as polygons: the --subdiv-* options are for cages, so they cannot be combined");
  if (static_cast<long long>(o.width) * o.height > kMaxImagePixels)
    throw InputError(std::to_string(o.width) + "x" + std::to_string(o.height) + ": more than " +
                     std::to_string(kMaxImagePixels) + " pixels");
  return o;
}

}  // namespace pbgi::cli

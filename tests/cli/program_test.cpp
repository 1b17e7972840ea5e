// The `pbgi` program as a user runs it: exit codes, the one-line error, no partial output.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/image_io.h"
#include "core/memory_budget.h"
#include "tests/cli/program_run.h"

namespace fs = std::filesystem;
using pbgi::test::files_in;
using pbgi::test::lines;
using pbgi::test::Run;
using pbgi::test::run;
using pbgi::test::scratch;
using pbgi::test::slurp;

namespace {

template <typename T>
void put(std::ofstream& out, T value) {  // little-endian hosts, as glTF's buffers are
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

// A flat grid of n x n quads (two triangles each) in z = 0 facing +z, marked as a Loop
// subdivision cage of `level`, drawn by `nodes` nodes: `name`.gltf and `name`.bin in `dir`.
void write_subdivision_grid(const fs::path& dir, const std::string& name, int n, int level, int nodes) {
  const int vertices = (n + 1) * (n + 1), indices = 6 * n * n;
  std::ofstream bin(dir / (name + ".bin"), std::ios::binary);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) put(bin, static_cast<float>(i) / n), put(bin, static_cast<float>(j) / n), put(bin, 0.0f);
  for (int v = 0; v < vertices; ++v) put(bin, 0.0f), put(bin, 0.0f), put(bin, 1.0f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      for (int k : {a, b, d, a, d, c}) put(bin, static_cast<std::uint16_t>(k));
    }
  std::string scene_nodes, node_list;
  for (int k = 0; k < nodes; ++k) {
    const std::string comma = k ? "," : "";
    scene_nodes += comma;
    scene_nodes += std::to_string(k);
    node_list += comma;
    node_list += "{\"mesh\":0,\"translation\":[0,0," + std::to_string(k) + "]}";
  }
  const int bytes = 24 * vertices;
  std::ofstream(dir / (name + ".gltf"))
      << "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[" << scene_nodes << "]}],\"nodes\":[" << node_list << "],"
      << "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1},\"indices\":2}],"
      << "\"extras\":{\"pbgi_subdivision\":{\"scheme\":\"loop\",\"level\":" << level << "}}}],"
      << "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" << vertices << ",\"type\":\"VEC3\",\"min\":[0,0,0],\"max\":[1,1,0]},"
      << "{\"bufferView\":0,\"byteOffset\":" << bytes / 2 << ",\"componentType\":5126,\"count\":" << vertices << ",\"type\":\"VEC3\"},"
      << "{\"bufferView\":1,\"componentType\":5123,\"count\":" << indices << ",\"type\":\"SCALAR\"}],"
      << "\"bufferViews\":[{\"buffer\":0,\"byteLength\":" << bytes << "},{\"buffer\":0,\"byteOffset\":" << bytes
      << ",\"byteLength\":" << 2 * indices << "}],\"buffers\":[{\"byteLength\":" << bytes + 2 * indices << ",\"uri\":\"" << name << ".bin\"}]}";
}

}  // namespace

TEST_CASE("Program: --help prints the usage and exits 0") {
  fs::path dir = scratch("help");
  Run r = run("--help", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("usage: pbgi") != std::string::npos);
  CHECK(r.out.find("--iterations") != std::string::npos);
}

TEST_CASE("Program: bad input gives one error line, a non-zero exit and no output file") {
  fs::path dir = scratch("bad");
  std::ofstream(dir / "garbage.gltf") << "{ this is not json";
  const char* cases[] = {
      "--frobnicate",
      "--width 0",
      "--width 1000000",
      "--height abc",
      "missing.gltf -o out.png",
      "garbage.gltf -o out.png",
      "-o /nonexistent-folder/out.png --width 8 --height 8",
      "-o out.jpg --width 8 --height 8",
      "-o . --width 8 --height 8",
      "--max-memory 4Q",
  };
  for (const char* args : cases) {
    CAPTURE(args);
    pbgi::test::check_one_error_line(run(args, dir), dir, 1);  // only garbage.gltf is there
  }
  Run missing = run("missing.gltf", dir);
  CHECK(missing.err.find("missing.gltf: no such file") != std::string::npos);
}

TEST_CASE("Program: renders the default scene to PNG and EXR with a one-line summary") {
  fs::path dir = scratch("render");
  Run png = run("-o out.png --width 40 --height 30 --samples 400 --threads 2", dir);
  REQUIRE(png.exit_code == 0);
  for (const char* field : {"samples=", "iterations=", "residual=", "solve=", "raster="})
    CHECK(png.err.find(field) != std::string::npos);
  CHECK(lines(png.err) == 1);
  Run exr = run("-o out.exr --width 40 --height 30 --samples 400 --threads 3", dir);
  REQUIRE(exr.exit_code == 0);
  CHECK(files_in(dir) == 2);  // out.png and out.exr, no temporaries
  // The EXR holds the linear image the PNG encodes.
  pbgi::Image linear = pbgi::read_float_image((dir / "out.exr").string());
  pbgi::Image8 encoded = pbgi::read_png8((dir / "out.png").string());
  REQUIRE(linear.width == 40);
  REQUIRE(encoded.width == 40);
  CHECK(pbgi::to_srgb8(linear).rgb == encoded.rgb);
}

TEST_CASE("Program: a scene without a camera is framed by a default camera, announced on stderr") {
  fs::path dir = scratch("bevy");
  Run r = run("'" PBGI_ASSETS_DIR "/cornell/bevy/CornellBox.glb' -o bevy.png --width 32 --height 32 --samples 300", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("has no camera") != std::string::npos);
  CHECK(fs::exists(dir / "bevy.png"));
}

TEST_CASE("Program: a sequence writes numbered frames, plain progress lines and JSON statistics") {
  fs::path dir = scratch("sequence");
  const std::string scene = "'" PBGI_ASSETS_DIR "/khronos/BoxAnimated/glTF-Binary/BoxAnimated.glb'";
  Run r = run(scene + " --frames 2:4 --fps 2 -o box.png --width 24 --height 24 --samples 200 --stats-json stats.jsonl", dir);
  REQUIRE(r.exit_code == 0);
  for (const char* name : {"box_0002.png", "box_0003.png", "box_0004.png"}) CHECK(fs::exists(dir / name));
  CHECK(!fs::exists(dir / "box_0001.png"));
  // Not a terminal: one plain progress line per frame.
  CHECK(r.err.find("pbgi: frame 4 (3/3, t=2.0000 s)") != std::string::npos);
  std::string stats = slurp(dir / "stats.jsonl");
  CHECK(lines(stats) == 3);
  CHECK(stats.find("{\"frame\":3,\"time\":1.5,") != std::string::npos);
  CHECK(stats.find("\"iterations\":") != std::string::npos);
  // A printf-style pattern and --quiet: the files, and nothing on stderr.
  Run q = run(scene + " --frames 0:1 -o 'shot_%03d.exr' --width 16 --height 16 --samples 100 --quiet", dir);
  CHECK(q.exit_code == 0);
  CHECK(q.err.empty());
  CHECK(fs::exists(dir / "shot_000.exr"));
  CHECK(fs::exists(dir / "shot_001.exr"));
}

TEST_CASE("Program: a frame rendered alone is identical to the same frame inside a sequence") {
  fs::path dir = scratch("alone");
  const std::string scene = "'" PBGI_ASSETS_DIR "/khronos/BoxAnimated/glTF-Binary/BoxAnimated.glb'";
  REQUIRE(run(scene + " --frames 0:3 --fps 2 -o seq.png --width 32 --height 32 --samples 300 --quiet", dir).exit_code == 0);
  REQUIRE(run(scene + " --time 1.5 -o alone.png --width 32 --height 32 --samples 300 --quiet", dir).exit_code == 0);
  pbgi::Image8 in_sequence = pbgi::read_png8((dir / "seq_0003.png").string());
  pbgi::Image8 alone = pbgi::read_png8((dir / "alone.png").string());
  CHECK(in_sequence.rgb == alone.rgb);
  // And the animation moves: frame 0 differs from frame 3.
  CHECK(pbgi::read_png8((dir / "seq_0000.png").string()).rgb != alone.rgb);
}

TEST_CASE("Program: --coherence sequences are the same for any thread count, the first frame is the cold one") {
  fs::path dir = scratch("coherence");
  const std::string scene = "'" PBGI_SOURCE_DIR "/scenes/two_rooms/two_rooms.gltf'";
  const std::string args = " --frames 0:2 --fps 4 --width 32 --height 32 --samples 400 --quiet";
  REQUIRE(run(scene + args + " --coherence warm --threads 1 -o one.exr --stats-json warm.jsonl", dir).exit_code == 0);
  REQUIRE(run(scene + args + " --coherence warm --threads 3 -o three.exr", dir).exit_code == 0);
  REQUIRE(run(scene + args + " --coherence 1 --threads 2 -o cloth.exr --stats-json cloth.jsonl", dir).exit_code == 0);
  REQUIRE(run(scene + args + " --threads 2 -o cold.exr", dir).exit_code == 0);
  auto image = [&](const std::string& name) { return pbgi::read_float_image((dir / name).string()).pixels; };
  for (const char* frame : {"_0000.exr", "_0001.exr", "_0002.exr"}) {
    CAPTURE(frame);
    CHECK(image(std::string("one") + frame) == image(std::string("three") + frame));
  }
  CHECK(image("one_0000.exr") == image("cold_0000.exr"));
  CHECK(image("cloth_0000.exr") == image("cold_0000.exr"));
  CHECK(image("cloth_0002.exr") != image("cold_0002.exr"));  // one iteration lags behind the door
  const std::string warm = slurp(dir / "warm.jsonl"), cloth = slurp(dir / "cloth.jsonl");
  CHECK(warm.find("\"warm\":false,\"reused_primitives\":0}") != std::string::npos);
  CHECK(warm.find("\"warm\":true,\"reused_primitives\":14}") != std::string::npos);
  CHECK(cloth.find("{\"frame\":2,") != std::string::npos);
  CHECK(cloth.find("\"iterations\":1,") != std::string::npos);
}

TEST_CASE("Program: with --keyframe-interval, a run that starts at a key frame renders that part of a long run exactly") {
  fs::path dir = scratch("keyframes");
  const std::string scene = "'" PBGI_SOURCE_DIR "/scenes/two_rooms/two_rooms.gltf'";
  const std::string args = " --fps 4 --width 32 --height 32 --samples 400 --coherence 1 --quiet";
  REQUIRE(run(scene + args + " --frames 0:5 --keyframe-interval 3 -o long.exr --stats-json long.jsonl", dir).exit_code == 0);
  REQUIRE(run(scene + args + " --frames 3:5 --keyframe-interval 3 -o shard.exr", dir).exit_code == 0);
  REQUIRE(run(scene + args + " --frames 0:5 -o plain.exr", dir).exit_code == 0);
  auto image = [&](const std::string& name) { return pbgi::read_float_image((dir / name).string()).pixels; };
  for (const char* frame : {"_0003.exr", "_0004.exr", "_0005.exr"}) {
    CAPTURE(frame);
    CHECK(image(std::string("long") + frame) == image(std::string("shard") + frame));
  }
  // Without key frames the long run's frames 4 and 5 carry frames 0-3's solve: not the shard's
  CHECK(image("plain_0004.exr") != image("shard_0004.exr"));
  CHECK(image("plain_0002.exr") == image("long_0002.exr"));  // before the key frame, the same run
  const std::string stats = slurp(dir / "long.jsonl");
  CHECK(stats.find("{\"frame\":3,") != std::string::npos);
  const std::size_t frame3 = stats.find("{\"frame\":3,"), frame4 = stats.find("{\"frame\":4,");
  CHECK(stats.substr(frame3, frame4 - frame3).find("\"warm\":false") != std::string::npos);  // frame 3 cold
  CHECK(stats.substr(frame4).find("\"warm\":true") != std::string::npos);
}

TEST_CASE("Program: with proxy meshes too, a frame rendered alone is identical to the same frame of a sequence") {
  fs::path dir = scratch("alone-proxy");
  const std::string scene = "'" PBGI_ASSETS_DIR "/khronos/CesiumMan/glTF-Binary/CesiumMan.glb'";
  const std::string common = " --width 32 --height 32 --proxy-ratio 0.25 --quiet";
  REQUIRE(run(scene + " --frames 0:1 --fps 1 -o seq.png" + common, dir).exit_code == 0);
  REQUIRE(run(scene + " --time 1 -o alone.png" + common, dir).exit_code == 0);
  CHECK(pbgi::read_png8((dir / "seq_0001.png").string()).rgb == pbgi::read_png8((dir / "alone.png").string()).rgb);
}

TEST_CASE("Program: bad sequence options are one-line errors") {
  fs::path dir = scratch("bad-sequence");
  for (const char* args : {"--frames 5:2", "--frames 1-3", "--fps 0 --frames 0:1", "-o 'x_%d_%d.png' --frames 0:1",
                           "-o 'x_%s.png' --frames 0:1", "-o 'x_%04d.png'", "--animation walk",
                           "--coherence 2", "--coherence cold --frames 0:1", "--coherence 0 --frames 0:1",
                           "--coherence --frames 0:1", "--coherence 1 --iterations 2 --frames 0:1",
                           "--keyframe-interval 4 --frames 0:1", "--keyframe-interval 0 --coherence 1 --frames 0:1",
                           "--keyframe-interval x --coherence 1 --frames 0:1"}) {
    CAPTURE(args);
    Run r = run(std::string(args) + " --width 8 --height 8 --samples 50", dir);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(files_in(dir) == 0);
  }
}

TEST_CASE("Program: --iteration-images writes one image per iteration, the last one the final image") {
  fs::path dir = scratch("iterations");
  const std::string size = " --width 32 --height 32 --samples 300 --quiet";
  REQUIRE(run("-o out.exr --iterations 3 --iteration-images 'it_%d.exr'" + size, dir).exit_code == 0);
  CHECK(files_in(dir) == 4);  // out.exr, it_1.exr .. it_3.exr, no temporaries
  for (const char* name : {"it_1.exr", "it_2.exr", "it_3.exr"}) CHECK(fs::exists(dir / name));
  auto image = [&](const char* name) { return pbgi::read_float_image((dir / name).string()).pixels; };
  CHECK(image("it_3.exr") == image("out.exr"));
  CHECK(image("it_1.exr") != image("it_2.exr"));  // the first bounce adds light
  // Until converged: as many images as iterations, named like --frames' outputs.
  fs::path converged = scratch("iterations-converged");
  Run r = run("-o out.png --iteration-images it.png --width 32 --height 32 --samples 300", converged);
  REQUIRE(r.exit_code == 0);
  const std::size_t at = r.err.find("iterations=");
  REQUIRE(at != std::string::npos);
  const int iterations = std::stoi(r.err.substr(at + 11));
  CHECK(iterations > 3);
  CHECK(files_in(converged) == iterations + 1);
  char last[32];
  std::snprintf(last, sizeof last, "it_%04d.png", iterations);
  CHECK(pbgi::read_png8((converged / last).string()).rgb == pbgi::read_png8((converged / "out.png").string()).rgb);
}

TEST_CASE("Program: --view samples draws the sample disks, the same for any thread count, and --view irradiance") {
  fs::path dir = scratch("sample-view");
  const std::string args = " --width 48 --height 48 --samples 400 --quiet --view samples";
  REQUIRE(run("-o one.exr --threads 1" + args, dir).exit_code == 0);
  REQUIRE(run("-o three.exr --threads 3" + args, dir).exit_code == 0);
  REQUIRE(run("-o shaded.exr --threads 3 --width 48 --height 48 --samples 400 --quiet", dir).exit_code == 0);
  pbgi::Image one = pbgi::read_float_image((dir / "one.exr").string());
  CHECK(one.pixels == pbgi::read_float_image((dir / "three.exr").string()).pixels);
  const pbgi::Image shaded = pbgi::read_float_image((dir / "shaded.exr").string());
  CHECK(one.pixels != shaded.pixels);
  // --view irradiance: the same scene in white, another image again.
  REQUIRE(run("-o irradiance.exr --width 48 --height 48 --samples 400 --quiet --view irradiance", dir).exit_code == 0);
  CHECK(pbgi::read_float_image((dir / "irradiance.exr").string()).pixels != shaded.pixels);
  int lit = 0;
  for (const auto& p : one.pixels) lit += p.x > 0.01f ? 1 : 0;
  CHECK(lit > 48 * 48 / 2);  // the box fills most of the frame
}

TEST_CASE("Program: bad teaching options are one-line errors") {
  fs::path dir = scratch("bad-teaching");
  for (const char* args : {"--view", "--view disks", "--view ''", "--iteration-images ''", "--iteration-images 'it_%d_%d.png'",
                           "--iteration-images it.jpg", "--iteration-images it.png --frames 0:1",
                           "--iteration-images /nonexistent-folder/it.png"}) {
    CAPTURE(args);
    pbgi::test::check_one_error_line(run(std::string(args) + " --width 8 --height 8 --samples 50", dir), dir, 0);
  }
}

TEST_CASE("Program: an OBJ subdivision cage renders the same for any thread count, a broken cage is one error line") {
  fs::path dir = scratch("cage");
  const std::string cage = "'" PBGI_ASSETS_DIR "/opensubdiv/shapes/catmark_torus.obj'";
  Run one = run(cage + " -o one.png --width 32 --height 32 --samples 300 --threads 1", dir);
  REQUIRE(one.exit_code == 0);
  CHECK(one.err.find("is a subdivision cage") != std::string::npos);
  Run two = run(cage + " -o two.png --width 32 --height 32 --samples 300 --threads 2 --subdiv-pixels 2", dir);
  Run same = run(cage + " -o same.png --width 32 --height 32 --samples 300 --threads 2", dir);
  REQUIRE(two.exit_code == 0);
  REQUIRE(same.exit_code == 0);
  CHECK(pbgi::read_png8((dir / "one.png").string()).rgb == pbgi::read_png8((dir / "same.png").string()).rgb);
  CHECK(pbgi::read_png8((dir / "one.png").string()).rgb != pbgi::read_png8((dir / "two.png").string()).rgb);  // finer

  std::ofstream(dir / "broken.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
  Run broken = run("broken.obj -o broken.png --width 8 --height 8", dir);
  CHECK(broken.exit_code == 1);
  CHECK(broken.err == "pbgi: error: broken.obj:4: vertex index 7 is out of range (3 vertices so far)\n");
  CHECK_FALSE(fs::exists(dir / "broken.png"));
  Run scheme = run(cage + " --subdiv-scheme sqrt3", dir);
  CHECK(scheme.err == "pbgi: error: --subdiv-scheme sqrt3: must be catmark, loop or bilinear\n");
}

TEST_CASE("Program: an artist proxy naming a mesh that does not exist is one error line and no output") {
  fs::path dir = scratch("bad_proxy");
  // One triangle (0,0,0), (1,0,0), (0,1,0); its primitive names mesh 5 of a one-mesh file as its proxy.
  std::ofstream(dir / "bad_proxy.gltf")
      << "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
         "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"extras\":{\"pbgi_proxy_mesh\":5}}]}],"
         "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
         "\"min\":[0,0,0],\"max\":[1,1,0]}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],"
         "\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,"
         "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA\"}]}";
  const Run r = run("bad_proxy.gltf --proxy-ratio 1 --width 8 --height 8 -o out.png", dir);
  CHECK(r.exit_code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("pbgi: error: bad_proxy.gltf: meshes[0].primitives[0]: extras.pbgi_proxy_mesh: mesh 5 does not exist") == 0);
  CHECK(files_in(dir) == 1);
}

TEST_CASE("Program: a file with an artist proxy turns proxy meshes on by itself, at ratio 1") {
  fs::path dir = scratch("artist_proxy_default");
  const std::string scene = "'" PBGI_SOURCE_DIR "/scenes/artist_proxy/artist_proxy.gltf'";
  const std::string common = " --width 32 --height 32 --quiet";
  REQUIRE(run(scene + " -o default.png" + common, dir).exit_code == 0);
  REQUIRE(run(scene + " --proxy-ratio 1 -o ratio1.png" + common, dir).exit_code == 0);
  REQUIRE(run(scene + " --proxy-ratio 0.5 -o ratio05.png" + common, dir).exit_code == 0);
  const auto image = [&](const char* name) { return pbgi::read_png8((dir / name).string()).rgb; };
  CHECK(image("default.png") == image("ratio1.png"));
  // The other meshes (the room) are decimated at 0.5: another image, so the ratio is honoured.
  CHECK(image("ratio05.png") != image("ratio1.png"));
}

TEST_CASE("Program: an input over the memory budget is one error line naming it, and nothing is written or lost") {
  fs::path dir = scratch("over-budget");
  const std::string bad = PBGI_SOURCE_DIR "/tests/assets/bad/";
  // 10^10 triangles: 763 instances of a 3200-triangle cage cut 64 ways per edge (4096 each).
  write_subdivision_grid(dir, "grid", 40, 6, 763);
  struct Case {
    std::string file, what;
  };
  const Case cases[] = {
      // 400 bytes: four nodes instancing 30 M vertices of an accessor without a buffer (zeros).
      {bad + "instanced_zero_accessor.gltf", "40000000 triangles in 4 mesh instances needs about "},
      // A 70-byte PNG whose header claims 60000 x 60000 texels, a glTF's base colour texture.
      {bad + "huge_texture.gltf", "images[0]: 60000x60000 texels needs about "},
      {"grid.gltf", "10000793600 subdivision surface triangles needs about "},
  };
  std::ofstream(dir / "out.png") << "an earlier image";
  for (const Case& c : cases) {
    CAPTURE(c.file);
    Run r = run("'" + c.file + "' -o out.png --max-memory 8G", dir);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("pbgi: error: " + c.file + ": " + c.what, 0) == 0);
    CHECK(r.err.find(", over the memory budget of 8 GB (--max-memory)\n") != std::string::npos);
    CHECK(slurp(dir / "out.png") == "an earlier image");
    CHECK(files_in(dir) == 3);  // out.png, grid.gltf, grid.bin: no temporary left behind
  }
  // With the default budget (half of physical memory) too, on any machine it is below the
  // 400-byte file's 62 GB.
  if (pbgi::memory::default_budget() < (60ull << 30)) {
    Run r = run("'" + cases[0].file + "' -o out.png", dir);
    CHECK(r.exit_code == 1);
    CHECK(r.err.rfind("pbgi: error: " + cases[0].file + ": " + cases[0].what, 0) == 0);
    CHECK(slurp(dir / "out.png") == "an earlier image");
  }
}

TEST_CASE("Program: under --max-memory a scene that fits renders, and one that does not is one error") {
  fs::path dir = scratch("max-memory");
  write_subdivision_grid(dir, "grid", 40, 2, 1);  // 51200 limit triangles, about 0.2 GB
  const std::string args = "grid.gltf --width 32 --height 32 --samples 300 --quiet";
  Run fits = run(args + " --max-memory 512M -o fits.png", dir);
  CHECK(fits.exit_code == 0);
  CHECK(fits.err.empty());
  CHECK(fs::exists(dir / "fits.png"));
  Run over = run(args + " --max-memory 190M -o over.png", dir);
  CHECK(over.exit_code == 1);
  CHECK(over.err == "pbgi: error: grid.gltf: 51200 subdivision surface triangles needs about 0.204 GB, over the memory budget "
                    "of 0.186 GB (--max-memory)\n");
  CHECK_FALSE(fs::exists(dir / "over.png"));
  // Too small for the frame itself: the image is named.
  Run frame = run(args + " --max-memory 64M -o frame.png", dir);
  CHECK(frame.err == "pbgi: error: a 32x32 image needs about 0.156 GB, over the memory budget of 0.0625 GB (--max-memory)\n");
  CHECK_FALSE(fs::exists(dir / "frame.png"));
}

TEST_CASE("Program: --batch renders every job in one process, a failing job names its line, the exit is 1") {
  fs::path dir = scratch("batch");
  std::ofstream(dir / "jobs.txt") << "# two stills, two failures\n"
                                     "-o a.png --width 24 --height 16\n"
                                     "--width 0\n"
                                     "missing.gltf -o c.png\n"
                                     "-o b.png --width 16 --height 24\n";
  Run r = run("--samples 200 --quiet --batch jobs.txt", dir);
  CHECK(r.exit_code == 1);
  CHECK(r.err == "pbgi: error: jobs.txt:3: --width 0: must be an integer from 1 to 16384\n"
                 "pbgi: error: jobs.txt:4: missing.gltf: no such file\n"
                 "pbgi: error: jobs.txt: 2 of 4 jobs failed\n");
  REQUIRE(fs::exists(dir / "a.png"));
  REQUIRE(fs::exists(dir / "b.png"));
  CHECK(!fs::exists(dir / "c.png"));
  // A job gives the image of the same command line run alone.
  REQUIRE(run("-o alone.png --width 16 --height 24 --samples 200 --quiet", dir).exit_code == 0);
  CHECK(slurp(dir / "alone.png") == slurp(dir / "b.png"));
  std::ofstream(dir / "good.txt") << "-o d.png --width 8 --height 8\n";
  CHECK(run("--samples 100 --quiet --batch good.txt", dir).exit_code == 0);
  CHECK(run("--batch absent.txt", dir).err == "pbgi: error: absent.txt: cannot read the batch file: No such file or directory\n");
}

TEST_CASE("Program: --stats-json gives every stage's time and the peak resident set, all plausible") {
  fs::path dir = scratch("stats_keys");
  REQUIRE(run("--frames 0:1 -o f.png --width 24 --height 24 --samples 200 --quiet --stats-json s.jsonl", dir).exit_code == 0);
  std::istringstream stats(slurp(dir / "s.jsonl"));
  std::string line;
  int frame = 0;
  while (std::getline(stats, line)) {
    CAPTURE(line);
    auto number = [&](const std::string& key) {
      const std::size_t at = line.find("\"" + key + "\":");
      REQUIRE(at != std::string::npos);
      return std::strtod(line.c_str() + at + key.size() + 3, nullptr);
    };
    for (const char* key : {"load_s", "pose_s", "tessellation_s", "placement_s", "solve_s", "gather_s", "raster_s",
                            "shade_s", "encode_s"})
      CHECK(number(key) >= 0);
    CHECK(number("gather_s") <= number("solve_s"));
    CHECK(number("shade_s") <= number("raster_s"));
    CHECK(number("encode_s") > 0);
    CHECK(number("peak_rss_bytes") > 1e6);
    if (frame == 0) CHECK(number("load_s") > 0);
    else CHECK(number("load_s") == 0);  // the scene is read once per run
    ++frame;
  }
  CHECK(frame == 2);
}

TEST_CASE("Program: a frame that cannot be written stops the sequence with one error line, earlier frames kept") {
  fs::path dir = scratch("sequence_write_error");
  fs::create_directories(dir / "f_0001.png");  // a folder where frame 1 goes
  Run r = run("--frames 0:3 -o f.png --width 16 --height 16 --samples 100 --quiet", dir);
  CHECK(r.exit_code == 1);
  CHECK(r.err == "pbgi: error: f_0001.png: cannot write image: Is a directory\n");
  CHECK(fs::exists(dir / "f_0000.png"));
  CHECK(!fs::exists(dir / "f_0002.png"));
  CHECK(!fs::exists(dir / "f_0003.png"));
}

TEST_CASE("Program: an image with no lit pixel gets a warning saying why it may be, a lit one none") {
  fs::path dir = scratch("unlit");
  // A flat cage seen from its back by the default camera: every face culled
  const std::string cage = "'" PBGI_ASSETS_DIR "/obj/back_facing_quad.obj'";
  Run r = run(cage + " -o back.png --width 32 --height 32 --samples 200", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("the image has no lit pixel") != std::string::npos);
  r = run("-o lit.png --width 32 --height 32 --samples 200", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("no lit pixel") == std::string::npos);
  CHECK(run(cage + " -o quiet.png --width 32 --height 32 --samples 200 --quiet", dir).err.empty());
}

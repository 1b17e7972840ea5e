// The `pbgi` program as a user runs it: exit codes, the one-line error, no partial output.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/image_io.h"

namespace fs = std::filesystem;

namespace {

struct Run {
  int exit_code;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty folder for one test's outputs.
fs::path scratch(const std::string& name) {
  fs::path dir = fs::path(PBGI_BINARY_DIR) / "cli-test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Run run(const std::string& args, const fs::path& dir) {
  std::string cmd = "cd '" + dir.string() + "' && '" PBGI_PROGRAM "' " + args + " > stdout.txt 2> stderr.txt";
  int status = std::system(cmd.c_str());
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
  fs::remove(dir / "stdout.txt");
  fs::remove(dir / "stderr.txt");
  return r;
}

int files_in(const fs::path& dir) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) n += entry.is_regular_file() ? 1 : 0;
  return n;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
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
  };
  for (const char* args : cases) {
    CAPTURE(args);
    Run r = run(args, dir);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("pbgi: error: ", 0) == 0);
    CHECK(files_in(dir) == 1);  // only garbage.gltf: nothing written, no temporary left behind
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
  Run r = run("'" PBGI_SOURCE_DIR "/../shared/assets/cornell/bevy/CornellBox.glb' -o bevy.png --width 32 --height 32 --samples 300", dir);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("has no camera") != std::string::npos);
  CHECK(fs::exists(dir / "bevy.png"));
}

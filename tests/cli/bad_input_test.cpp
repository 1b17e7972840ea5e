// The bad-input corpus (tests/assets/bad/manifest.txt): every malformed file or command line
// listed there, given to the `pbgi` program, is one error line naming the input and the
// problem, a non-zero exit, no output file, and an earlier output file left as it was; the
// broken images, which the program renders without, are one warning line naming them.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "tests/cli/program_run.h"

namespace fs = std::filesystem;
using namespace pbgi::test;  // NOLINT: the helpers of tests/cli/program_run.h

namespace {

const std::string kBad = PBGI_SOURCE_DIR "/tests/assets/bad/";
const std::string kEarlier = "an earlier image";
// Small enough that an input the program wrongly accepts still finishes quickly (and fails).
const std::string kSmall = " --width 8 --height 8 --samples 64 --iterations 1 --quiet";

struct Case {
  int line;
  std::string input;     // a file under tests/assets/bad/, "args: ..." for a command line
  std::string options;   // after the file: options of its command line (e.g. --obj-as cage)
  std::string expected;  // a substring of the error (or warning) line
  bool warning = false;  // "warning: FILE": rendered, with one warning line
};

std::vector<Case> read_manifest() {
  std::ifstream in(kBad + "manifest.txt");
  REQUIRE(in);
  std::vector<Case> cases;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.empty() || text[0] == '#') continue;
    const std::size_t bar = text.find(" | ");
    REQUIRE_MESSAGE(bar != std::string::npos, "manifest.txt:" << line << ": expected INPUT | SUBSTRING");
    const bool warning = text.rfind("warning: ", 0) == 0;
    const std::size_t from = warning ? 9 : 0;
    std::string input = text.substr(from, bar - from), options;
    const std::size_t space = input.find(' ');
    if (input.rfind("args: ", 0) != 0 && space != std::string::npos) {
      options = input.substr(space);  // (with its leading space)
      input.resize(space);
    }
    cases.push_back({line, input, options, text.substr(bar + 3), warning});
  }
  return cases;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// Runs every case of the manifest whose input starts with `prefix` ("gltf/", "args: ", ...).
void check_cases(const std::string& prefix) {
  int n = 0;
  for (const Case& c : read_manifest()) {
    if (c.input.rfind(prefix, 0) != 0) continue;
    ++n;
    CAPTURE(c.line);
    CAPTURE(c.input);
    const fs::path dir = scratch("bad-input-" + prefix.substr(0, prefix.find_first_of("/:")));  // emptied for each case
    std::ofstream(dir / "out.png") << kEarlier;
    std::ofstream(dir / "render.png") << kEarlier;  // the default output
    const bool is_args = c.input.rfind("args: ", 0) == 0;
    std::string named;  // what the error or warning line names first
    std::string args;
    if (is_args) {
      // The options under test come last, so they override the small defaults.
      args = kSmall + " " + replace_all(c.input.substr(6), "{assets}", PBGI_ASSETS_DIR);
    } else {
      named = kBad + c.input;
      REQUIRE_MESSAGE(fs::exists(named), "manifest.txt:" << c.line << ": no file " << named);
      args = "'" + named + "' -o out.png" + kSmall + c.options;
    }
    const Run r = run(args, dir);
    if (c.warning) {
      CHECK(r.exit_code == 0);
      CHECK(lines(r.err) == 1);
      CHECK(r.err.rfind("pbgi: warning: " + named, 0) == 0);
      CHECK(r.err.find(c.expected) != std::string::npos);
      CHECK(slurp(dir / "out.png").rfind("\x89PNG", 0) == 0);  // the image, without the texture
      continue;
    }
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.rfind("pbgi: error: " + named, 0) == 0);
    CHECK(r.err.find(c.expected) != std::string::npos);
    CHECK(r.out.empty());
    CHECK(slurp(dir / "out.png") == kEarlier);
    CHECK(slurp(dir / "render.png") == kEarlier);
    CHECK(files_in(dir) == 2);  // nothing written beside them, no temporary left behind
    if (!is_args) {
      // With no earlier file, none is created.
      CHECK(run("'" + named + "' -o fresh.exr" + kSmall + c.options, dir).exit_code == 1);
      CHECK_FALSE(fs::exists(dir / "fresh.exr"));
    }
  }
  CHECK(n > 0);
}

}  // namespace

TEST_CASE("Bad input: the manifest lists every file of the corpus once, at least 50 of them errors") {
  std::vector<std::string> listed;
  int errors = 0;
  for (const Case& c : read_manifest()) {
    errors += c.warning ? 0 : 1;
    if (c.input.rfind("args: ", 0) != 0) listed.push_back(c.input);
  }
  CHECK(errors >= 50);
  std::sort(listed.begin(), listed.end());
  CHECK(std::adjacent_find(listed.begin(), listed.end()) == listed.end());
  for (const char* folder : {"gltf", "glb", "obj", "images"})
    for (const auto& entry : fs::directory_iterator(kBad + folder)) {
      const std::string name = std::string(folder) + "/" + entry.path().filename().string();
      const std::string ext = entry.path().extension().string();
      if (ext == ".gltf" || ext == ".glb" || ext == ".obj") CHECK_MESSAGE(std::binary_search(listed.begin(), listed.end(), name), name);
    }
}

// One test per kind of input, so that ctest runs them side by side.
TEST_CASE("Bad input: glTF files of the manifest") { check_cases("gltf/"); }
TEST_CASE("Bad input: GLB files of the manifest") { check_cases("glb/"); }
TEST_CASE("Bad input: OBJ files of the manifest, cages and polygons") { check_cases("obj/"); }
TEST_CASE("Bad input: glTF files with broken images of the manifest") { check_cases("images/"); }
TEST_CASE("Bad input: command lines of the manifest") { check_cases("args: "); }

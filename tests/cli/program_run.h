// Running the `pbgi` program as a user does, for the tests of tests/cli/: its exit code, its
// output streams, and the files it leaves in a folder.
#pragma once

#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pbgi::test {

namespace fs = std::filesystem;

struct Run {
  int exit_code;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh, empty folder for one test's outputs.
inline fs::path scratch(const std::string& name) {
  fs::path dir = fs::path(PBGI_BINARY_DIR) / "cli-test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline Run run(const std::string& args, const fs::path& dir) {
  std::string cmd = "cd '" + dir.string() + "' && '" PBGI_PROGRAM "' " + args + " > stdout.txt 2> stderr.txt";
  int status = std::system(cmd.c_str());
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
  fs::remove(dir / "stdout.txt");
  fs::remove(dir / "stderr.txt");
  return r;
}

inline int files_in(const fs::path& dir) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) n += entry.is_regular_file() ? 1 : 0;
  return n;
}

inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A run that must fail as bad input does: exit 1, one "pbgi: error: " line on stderr, and
// `files` files in `dir` (nothing written, no temporary left behind).
inline void check_one_error_line(const Run& r, const fs::path& dir, int files) {
  CHECK(r.exit_code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.rfind("pbgi: error: ", 0) == 0);
  CHECK(files_in(dir) == files);
}

}  // namespace pbgi::test

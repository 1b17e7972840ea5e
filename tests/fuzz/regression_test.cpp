// Every input of tests/assets/fuzz-regressions/manifest.txt, given to the fuzz harness that
// found it (fuzz/inputs.h), is the one clear answer the manifest names: an InputError of one
// line, or acceptance with a warning. Under tests/sanitizers.sh, also without a sanitizer report.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/memory_budget.h"
#include "fuzz/inputs.h"

namespace fs = std::filesystem;

TEST_CASE("Fuzz regressions: each input the fuzzers found is one clear error or warning, as the manifest says") {
  const fs::path dir = PBGI_SOURCE_DIR "/tests/assets/fuzz-regressions";
  std::ifstream manifest(dir / "manifest.txt");
  REQUIRE(manifest);
  pbgi::memory::set_budget(pbgi::fuzz::kBudget);
  int cases = 0;
  std::string text;
  for (int line = 1; std::getline(manifest, text); ++line) {
    if (text.empty() || text[0] == '#') continue;
    CAPTURE(line);
    const std::size_t bar = text.find(" | "), slash = text.find('/');
    REQUIRE(bar != std::string::npos);
    REQUIRE(slash < bar);
    const std::string file = text.substr(0, bar), expected = text.substr(bar + 3);
    CAPTURE(file);
    const pbgi::fuzz::Input input = pbgi::fuzz::input_named(file.substr(0, slash));
    REQUIRE(static_cast<bool>(input));
    std::ifstream in(dir / file, std::ios::binary);
    REQUIRE(in);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string error;
    try {
      input(bytes.data(), bytes.size());
    } catch (const pbgi::InputError& e) {
      error = e.what();
    }
    if (expected.rfind("error: ", 0) == 0) {
      CHECK(error.find(expected.substr(7)) != std::string::npos);
      CHECK(error.find('\n') == std::string::npos);
    } else {
      REQUIRE(expected.rfind("warning: ", 0) == 0);
      CHECK(error.empty());
      bool warned = false;
      for (const std::string& w : pbgi::fuzz::warnings()) warned = warned || w.find(expected.substr(9)) != std::string::npos;
      CHECK(warned);
    }
    ++cases;
  }
  CHECK(cases > 0);
}

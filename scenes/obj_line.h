// One line of an OBJ or MTL file as pbgi's strict readers see it (scenes/subdivision/obj_cage.h,
// scenes/obj_scan.h, scenes/mtl_material.h): its whitespace-separated words, the file and line
// number it came from, and checked numbers. Every error is InputError "file:line: problem".
//
// Numbers are read with std::from_chars: correctly rounded, the same bits on every machine, and
// a word that is not entirely a number is an error (tinyobjloader's own reader would read it as
// 0 and round through libm's pow; see docs/obj.md).
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"

namespace pbgi::scenes {

struct ObjLine {
  const std::string& source;
  int number;
  std::vector<std::string> words;

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(source + ":" + std::to_string(number) + ": " + problem);
  }
  // words[i] as a T, entirely; floating-point values must be finite.
  template <typename T>
  T number_at(std::size_t i, const char* what) const {
    if (i >= words.size()) fail(std::string("missing ") + what);
    const std::string& w = words[i];
    T value{};
    auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), value);
    if (ec != std::errc() || end != w.data() + w.size()) fail(std::string("malformed ") + what + " '" + w + "'");
    if constexpr (std::is_floating_point_v<T>)
      if (!std::isfinite(value)) fail(std::string(what) + " '" + w + "' is not finite");
    return value;
  }
};

// The words of `text` (up to a '#', which starts a comment), split at spaces, tabs and '\r'.
std::vector<std::string> obj_words(const std::string& text);

// The lines of `text` as tinyobjloader splits them: at "\n", "\r\n" or a lone "\r".
std::vector<std::string> obj_lines(const std::string& text);

// An OBJ index `text` (1-based, negative: counting back from the last of `count` so far) as a
// 0-based index. `what` names it in messages ("vertex index", "texture coordinate index", ...).
int obj_index(const ObjLine& line, const std::string& text, int count, const char* what, const char* counted);

}  // namespace pbgi::scenes

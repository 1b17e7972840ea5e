// A number from the command line, in range, or one InputError line saying what was expected
// (e.g. "--width 0: must be an integer from 1 to 16384").
#pragma once

#include <charconv>
#include <limits>
#include <string>

#include "core/error.h"

namespace pbgi::cli {

template <typename T>
T parse_number(const std::string& option, const std::string& text, T lo, T hi) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  bool ok = ec == std::errc() && ptr == end && !text.empty() && value >= lo && value <= hi;
  if (!ok) {
    std::string kind = std::numeric_limits<T>::is_integer ? "an integer" : "a number";
    throw InputError(option + " " + (text.empty() ? "''" : text) + ": must be " + kind + " from " +
                     std::to_string(lo) + " to " + std::to_string(hi));
  }
  return value;
}

}  // namespace pbgi::cli

// Shared helpers of tests/scenes.
#pragma once

#include <functional>
#include <string>

#include "core/error.h"

namespace pbgi::scenes::test {

// The InputError message fn throws, or "" when it throws none.
inline std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace pbgi::scenes::test

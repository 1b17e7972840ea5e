// The path tracer's progress on stderr: one line redrawn in place on a terminal (rows done,
// samples per second, rays per second, ETA), a plain line every few seconds otherwise, nothing
// when quiet.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pbgi::reference {

class ProgressLine {
 public:
  ProgressLine(int width, int samples_per_pixel, bool quiet);
  // reference::PathTraceProgress's arguments.
  void update(std::size_t rows_done, std::size_t rows, std::uint64_t rays, double seconds);
  void finish();

 private:
  int width_;
  int samples_per_pixel_;
  bool quiet_;
  bool terminal_;
  double last_print_ = 0.0;  // seconds at the last line printed
  std::size_t shown_ = 0;
};

}  // namespace pbgi::reference

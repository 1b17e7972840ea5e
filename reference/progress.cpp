#include "reference/progress.h"

#include <unistd.h>

#include <cstdio>

namespace pbgi::reference {

ProgressLine::ProgressLine(int width, int samples_per_pixel, bool quiet)
    : width_(width), samples_per_pixel_(samples_per_pixel), quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1) {}

void ProgressLine::update(std::size_t rows_done, std::size_t rows, std::uint64_t rays, double seconds) {
  if (quiet_ || rows_done <= shown_) return;
  const bool last = rows_done == rows;
  // A terminal line four times a second; a log line every 10 s (and the last one)
  if (!last && seconds - last_print_ < (terminal_ ? 0.25 : 10.0)) return;
  last_print_ = seconds;
  shown_ = rows_done;
  const double samples = static_cast<double>(rows_done) * width_ * samples_per_pixel_;
  const double samples_per_second = seconds > 0 ? samples / seconds : 0.0;
  const double rays_per_second = seconds > 0 ? static_cast<double>(rays) / seconds : 0.0;
  const double eta = rows_done > 0 ? seconds * static_cast<double>(rows - rows_done) / static_cast<double>(rows_done) : 0.0;
  const int percent = static_cast<int>(100 * rows_done / rows);
  if (terminal_) {
    const int bar_width = 30;
    char bar[bar_width + 1];
    const int filled = static_cast<int>(bar_width * rows_done / rows);
    for (int i = 0; i < bar_width; ++i) bar[i] = i < filled ? '#' : '.';
    bar[bar_width] = '\0';
    std::fprintf(stderr, "\rpbgi: path tracing [%s] %3d%%, %.3g Msamples/s, %.3g Mrays/s, ETA %.0f s   ", bar, percent,
                 samples_per_second * 1e-6, rays_per_second * 1e-6, eta);
  } else {
    std::fprintf(stderr, "pbgi: path tracing %3d%% (%zu/%zu rows), %.3g Msamples/s, %.3g Mrays/s, ETA %.0f s\n", percent,
                 rows_done, rows, samples_per_second * 1e-6, rays_per_second * 1e-6, eta);
  }
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (!quiet_ && terminal_ && shown_ > 0) std::fputc('\n', stderr);
}

}  // namespace pbgi::reference

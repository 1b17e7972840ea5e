#include "cli/sequence.h"

#include <unistd.h>

#include <charconv>
#include <filesystem>

#include "core/error.h"

namespace pbgi::cli {
namespace {

// Finds the one frame-number directive: '%', optional '0' and width digits, 'd'.
bool find_directive(const std::string& pattern, std::size_t& begin, std::size_t& end) {
  std::size_t found = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    std::size_t j = i + 1;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    if (j >= pattern.size() || pattern[j] != 'd' || j - i > 4)
      throw InputError(pattern + ": the output pattern may only contain one %d or %0Nd (N < 10)");
    begin = i;
    end = j + 1;
    ++found;
    i = j;
  }
  if (found > 1) throw InputError(pattern + ": the output pattern has more than one frame number");
  return found == 1;
}

}  // namespace

FrameRange parse_frame_range(const std::string& option, const std::string& text) {
  FrameRange r;
  std::size_t colon = text.find(':');
  auto number = [&](const std::string& s, int& out) {
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
  };
  bool ok = colon != std::string::npos && number(text.substr(0, colon), r.first) &&
            number(text.substr(colon + 1), r.last) && r.first >= 0 && r.first <= r.last && r.last <= 1000000;
  if (!ok) throw InputError(option + " " + text + ": must be FIRST:LAST with 0 <= FIRST <= LAST <= 1000000");
  return r;
}

void check_frame_pattern(const std::string& pattern) {
  std::size_t b = 0, e = 0;
  find_directive(pattern, b, e);
}

std::string frame_output_name(const std::string& pattern, int frame) {
  std::size_t b = 0, e = 0;
  if (find_directive(pattern, b, e)) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, pattern.substr(b, e - b).c_str(), frame);
    return pattern.substr(0, b) + buffer + pattern.substr(e);
  }
  std::filesystem::path p(pattern);
  char number[32];
  std::snprintf(number, sizeof number, "_%04d", frame);
  return (p.parent_path() / (p.stem().string() + number + p.extension().string())).string();
}

Progress::Progress(int total, bool quiet)
    : total_(total), quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

void Progress::frame_done(int done, int frame, float time, const std::string& output) {
  if (quiet_) return;
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double rate = elapsed > 0 ? done / elapsed : 0.0;
  double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  if (terminal_) {
    const int width = 30;
    int filled = total_ > 0 ? done * width / total_ : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\rpbgi: [%s] %d/%d frames, %.2f frames/s, ETA %.0f s   ", bar.c_str(), done, total_, rate, eta);
  } else {
    std::fprintf(stderr, "pbgi: frame %d (%d/%d, t=%.4f s) -> %s, %.2f frames/s, ETA %.0f s\n", frame, done, total_,
                 time, output.c_str(), rate, eta);
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (!quiet_ && terminal_) std::fputc('\n', stderr);
}

}  // namespace pbgi::cli

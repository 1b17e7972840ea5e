// Rendering sequences: frame ranges, numbered output names, and progress reporting.
//
// A sequence is frames A..B inclusive at F frames per second; frame n is the scene posed at
// time n / F seconds. By default every frame is solved from scratch, so a frame rendered alone
// and the same frame inside a sequence are bit-identical (a sharded render gives exactly the
// images of one long render); --coherence (shading/frame_coherence.h) trades that for speed. Without a camera in the file, the default framing camera frames the scene
// as posed at time 0, for stills and every frame of a sequence alike, so it never moves.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace pbgi::cli {

struct FrameRange {
  int first = 0, last = 0;
  int count() const { return last - first + 1; }
};

// "A:B" with 0 <= A <= B <= 1000000; throws InputError naming the option otherwise.
FrameRange parse_frame_range(const std::string& option, const std::string& text);

// The output name of frame n: `pattern` with a printf-style "%d" / "%0Nd" replaced, or, when it
// has none, "_%04d" inserted before the extension (out.png -> out_0012.png). Throws InputError
// for a pattern with another % directive or more than one.
std::string frame_output_name(const std::string& pattern, int frame);
void check_frame_pattern(const std::string& pattern);

// Progress on stderr: a bar redrawn in place on a terminal, one plain line per frame otherwise,
// nothing when quiet.
class Progress {
 public:
  Progress(int total, bool quiet);
  void frame_done(int done, int frame, float time, const std::string& output);
  void finish();

 private:
  int total_;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pbgi::cli

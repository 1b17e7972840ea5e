// What each libFuzzer harness of fuzz/ does with an input (docs/fuzzing.md): one function per
// reader of the program, shared by the harnesses (fuzz/main.cpp) and by the regression test of
// the inputs they found (tests/fuzz/, tests/assets/fuzz-regressions/).
//
// Each function gives its bytes to one reader and returns, or throws pbgi::InputError (the
// program's one-line error), under the memory budget kBudget. Anything else is a finding: a
// crash, a sanitizer report, an out-of-memory (libFuzzer's -rss_limit_mb), or another exception,
// which the program would print as an error line naming no input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace pbgi::fuzz {

// Far below libFuzzer's -rss_limit_mb=2048 even with ASan's shadow memory and quarantine, so an
// input that would exhaust memory is one the budget must refuse, as the program does.
inline constexpr std::uint64_t kBudget = 256ull << 20;

// (a) A glTF or GLB file (told apart by its first bytes, as the program does) read into a
//     GltfAsset and posed into a Scene with the default selection.
void gltf(const std::uint8_t* data, std::size_t size);
// (b) An OBJ file as both of the program's readers take it: a subdivision cage with OpenSubdiv's
//     tag lines, parsed and validated; then a polygon scene (scenes/obj_scene.h) whose folder
//     holds the same bytes as input.mtl, so `mtllib input.mtl` reads the input as its MTL too.
void obj(const std::uint8_t* data, std::size_t size);
// (c) A texture image decoded by scenes/texture.h (stb_image), then sampled, box-filtered and
//     averaged, so that every decoded texel is read.
void texture(const std::uint8_t* data, std::size_t size);
// (d) A command line, split into argv at spaces, tabs and line breaks (no quoting), read by
//     cli::parse_options, then the frame names a sequence derives from it.
void options(const std::uint8_t* data, std::size_t size);
// (e) A glTF or GLB file through the whole pipeline as the program renders one frame: load, the
//     memory checks, pose, glTF subdivision surfaces, the default camera when the file has none,
//     then an 8x8 image from 64 samples and one solver iteration, on two threads.
void pipeline(const std::uint8_t* data, std::size_t size);

using Input = void (*)(const std::uint8_t* data, std::size_t size);

// The warnings the last input gave (each input clears them first), for the regression test.
const std::vector<std::string>& warnings();

// Aborts with a message when `e`'s message is empty or more than one line.
void check_one_line(const InputError& e);

// Sets the budget and runs `input`: returns normally when it returns or throws an InputError
// whose message is one non-empty line; aborts with a message on an InputError of several lines.
void run(Input input, const std::uint8_t* data, std::size_t size);

// The input function of a harness by its name ("gltf", ...), or nullptr.
Input input_named(const std::string& name);

}  // namespace pbgi::fuzz

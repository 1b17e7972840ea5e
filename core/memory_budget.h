// The memory budget: every allocation whose size an input drives (accessor counts times
// instances, tessellation rates, texture sizes, the image, the sample count) is estimated and
// checked here before it is made, so that no input can exhaust the machine: over the budget is
// one InputError, at once, before the memory is touched (docs/command-line.md, "Memory budget").
//
// Conventions:
//  - One budget per process, set by the program before any work (--max-memory). Default: half of
//    physical memory (sysconf(_SC_PHYS_PAGES) * _SC_PAGE_SIZE). Half, because the machine is
//    shared (other processes, the page cache) and the estimates below are of pipeline peaks
//    measured on real scenes, which another scene may exceed by some tens of percent: half keeps
//    a scene accepted by the budget clear of the out-of-memory killer.
//  - held() is what the run keeps throughout (the image and samples its options ask for, the
//    loaded file); the program sets it as it learns them, and every check adds it to its own
//    estimate. It is 0 unless set, so library code and tests check their estimates alone.
//  - Sizes are in bytes; "G" is 2^30 bytes in --max-memory and in messages alike.
//  - The cost model's constants are bytes per element of the pipeline's peak (per vertex, per
//    triangle, per pixel, per sample, per texel), measured with /usr/bin/time -v on real runs;
//    an estimate errs high, never low.
#pragma once

#include <cstdint>
#include <string>

#include "core/error.h"

namespace pbgi::memory {

// What require() throws: an InputError, told apart where other input errors are only warnings
// (an image that fails to decode; one over the budget stops the run).
struct OverBudget : InputError {
  using InputError::InputError;
};

std::uint64_t physical_memory();
std::uint64_t default_budget();  // physical_memory() / 2
std::uint64_t budget();
void set_budget(std::uint64_t bytes);
std::uint64_t held();
void set_held(std::uint64_t bytes);

// "512M", "4G", "1.5G", "64K", "1T" (case-insensitive, 2^10 steps) or a plain number of bytes;
// at least 1M. Throws InputError "<option> <text>: must be ..." for anything else.
std::uint64_t parse_size(const std::string& option, const std::string& text);

// "14.7 GB": bytes / 2^30 to three significant digits (whole numbers from 1000 on).
std::string gigabytes(std::uint64_t bytes);

// Throws OverBudget "<what> needs about N GB, over the memory budget of M GB (--max-memory)" when
// held() + bytes is over budget(). `what` names the input and the thing ("scene.gltf: 40 million
// triangles in 4 instances").
void require(std::uint64_t bytes, const std::string& what);

// The cost model. Each function is the peak the program reaches for its part; the checks add
// them up. Fitted to runs at --threads 2 (docs/command-line.md), with about 15% to spare.
//
// A frame: the program's own base (thread stacks, libraries, allocator arenas) and its
// image-sized buffers; `per_pixel_gi`: some material gathers at every pixel
// (shading/per_pixel_gi.h), whose buffers are larger.
std::uint64_t frame_bytes(std::uint64_t width, std::uint64_t height, bool per_pixel_gi);
// A posed scene of `vertices` and `triangles` as the renderer takes it through placement (its
// refined copy), the solve and rasterisation, back samples of double-sided materials included;
// with keep_frame_state(true) (the program's --coherence), also what a frame keeps for the next.
std::uint64_t scene_bytes(std::uint64_t vertices, std::uint64_t triangles);
void keep_frame_state(bool keep);
// The samples that placement makes beyond the scene's own vertices (the mesh refined to them).
std::uint64_t sample_bytes(std::uint64_t samples);
// A tessellated limit surface: scene_bytes of its mesh plus the stencils and cage GI it carries.
std::uint64_t tessellation_bytes(std::uint64_t vertices, std::uint64_t triangles);
// Decoding a width x height texture: stb's buffers and the RGBA copy kept (16-bit PNGs are
// decoded at 16 bits first); texture_kept_bytes of it stays for the whole run.
std::uint64_t texture_decode_bytes(std::uint64_t width, std::uint64_t height, bool sixteen_bit);
std::uint64_t texture_kept_bytes(std::uint64_t width, std::uint64_t height);

}  // namespace pbgi::memory

// How far an image is from a reference: the metrics of `pbgi compare` (docs/compare.md).
//
// Conventions:
//  - A is the image under test, B the reference; both linear RGB of the same size (core/image.h).
//  - A mask, when given, has one byte per pixel (row 0 at the top, like Image): 0 leaves the pixel
//    out of every metric, anything else keeps it.
//  - Norms are Euclidean over the three channels of every compared pixel: ||B||^2 is the sum of
//    R^2 + G^2 + B^2 over the pixels.
//  - Luminance is Rec. 709's Y = 0.2126 R + 0.7152 G + 0.0722 B (glTF's and sRGB's primaries).
//  - Sums are in double, in pixel order (row by row), so every figure is the same on every machine.
//  - A region is a half-open pixel rectangle [x0, x1) x [y0, y1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image.h"

namespace pbgi {

struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};

// One block of the image and how wrong it is.
struct RegionError {
  PixelRect rect;
  std::size_t pixels = 0;       // compared pixels in the block
  double relative_error = 0.0;  // ||A - B|| / ||B|| over the block, the denominator floored (below)
  double mean_ratio = 0.0;      // mean luminance of A / of B in the block (0 when B's is 0)
};

struct ImageComparison {
  std::size_t pixels = 0;            // pixels compared (not masked out)
  double mean_luminance_a = 0.0;     // mean Y of A over the compared pixels
  double mean_luminance_b = 0.0;
  double mean_ratio = 0.0;           // mean_luminance_a / mean_luminance_b (0 when B's is 0)
  double channel_mean_ratio[3] = {}; // the same per channel R, G, B
  double norm_b = 0.0;               // ||B||
  double relative_l2 = 0.0;          // ||A - B|| / ||B||
  // s minimising ||s A - B||: <A, B> / <A, A> (1 when A is black: every s is as good).
  double exposure_scale = 1.0;
  double matched_relative_l2 = 0.0;  // ||s A - B|| / ||B||
  // The reference level of relative errors per pixel and per block: the root mean square of |B|
  // over the compared pixels, times kRelativeFloor. A pixel darker than this level counts as this
  // level, so that a near-black pixel's noise is not an infinite relative error.
  double relative_floor = 0.0;
  std::vector<RegionError> worst;    // the worst blocks, worst first (compare_images' `worst_count`)
};

inline constexpr double kRelativeFloor = 0.01;

// Compares `a` with the reference `b`, which must have a's size (PBGI_ASSERT). `mask` is empty
// (every pixel compared) or has one byte per pixel. The image is cut into `block` x `block`
// blocks from the top-left (the last row and column of blocks may be smaller); the `worst_count`
// with the largest relative error are returned, ties broken by position (row, then column).
// Blocks with no compared pixel are skipped. When B is black over the compared pixels, the
// relative errors are 0 for an A that is black too and infinite otherwise.
ImageComparison compare_images(const Image& a, const Image& b, const std::vector<std::uint8_t>& mask, int block = 16,
                               int worst_count = 5);

// Per-pixel relative error |A - B| / max(|B|, floor), |.| the Euclidean norm of a pixel's RGB,
// with the comparison's relative_floor; -1 where the mask leaves the pixel out.
std::vector<float> relative_error_per_pixel(const Image& a, const Image& b, const std::vector<std::uint8_t>& mask,
                                            double floor);

// The emitter mask of --mask-emitters: 0 where a pixel of A or B has a channel above `threshold`,
// and in the 8 pixels around each such pixel (the light's edge, which anti-aliasing spreads);
// 1 elsewhere.
std::vector<std::uint8_t> emitter_mask(const Image& a, const Image& b, float threshold);

// Clears the mask in `rect` (clipped to the image); an empty mask is first filled with 1.
void exclude_rect(std::vector<std::uint8_t>& mask, int width, int height, const PixelRect& rect);

}  // namespace pbgi

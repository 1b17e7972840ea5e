#include "core/error_ramp.h"

#include "core/error.h"

namespace pbgi {
namespace {

constexpr int kStops = 5;
constexpr std::uint8_t kStop[kStops][3] = {{0, 0, 0}, {0, 0, 255}, {0, 255, 0}, {255, 255, 0}, {255, 0, 0}};

}  // namespace

std::array<std::uint8_t, 3> error_ramp_colour(float error, float scale) {
  if (error < 0.0f) return {128, 128, 128};               // not compared
  const float t = error / scale;
  if (!(t <= 1.0f)) return {255, 255, 255};               // above the scale, or NaN
  // Between stops k and k + 1, rounded to nearest.
  const float position = t * (kStops - 1);
  const int k = position >= kStops - 1 ? kStops - 2 : static_cast<int>(position);
  const float f = position - static_cast<float>(k);
  std::array<std::uint8_t, 3> colour{};
  for (int c = 0; c < 3; ++c) {
    const float v = kStop[k][c] + f * (static_cast<float>(kStop[k + 1][c]) - kStop[k][c]);
    colour[c] = static_cast<std::uint8_t>(v + 0.5f);
  }
  return colour;
}

Image8 error_ramp_image(const std::vector<float>& error, int width, int height, float scale) {
  PBGI_ASSERT(error.size() == static_cast<std::size_t>(width) * height);
  PBGI_ASSERT(scale > 0.0f);
  Image8 out{width, height, std::vector<std::uint8_t>(error.size() * 3)};
  for (std::size_t i = 0; i < error.size(); ++i) {
    const std::array<std::uint8_t, 3> colour = error_ramp_colour(error[i], scale);
    for (int c = 0; c < 3; ++c) out.rgb[i * 3 + c] = colour[c];
  }
  return out;
}

}  // namespace pbgi

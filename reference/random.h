// The path tracer's random numbers: a counter-based stream per (pixel, sample), so that every
// path, and so every pixel, is a pure function of its pixel index and sample index whatever
// thread traces it or in which order (the image is the same bits for any thread count).
//
// SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number generators"): the
// n-th number of a stream with key k is mix(k + (n + 1) * golden), mix being the finaliser of
// MurmurHash3 as SplitMix64 tunes it. The key mixes the pixel index and the sample index with
// the same finaliser. Integer arithmetic only, so the same on every compiler and machine.
#pragma once

#include <cstdint>

namespace pbgi::reference {

class PathRandom {
 public:
  PathRandom(std::uint64_t pixel, std::uint64_t sample) : key_(mix(mix(pixel + kGolden) ^ (sample * kOdd))) {}

  // The next number of the stream, uniform in [0, 1): 24 random bits, so exactly representable.
  float uniform() { return static_cast<float>(next() >> 40) * 0x1.0p-24f; }

 private:
  static constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ull;
  static constexpr std::uint64_t kOdd = 0xd1342543de82ef95ull;  // odd, for the sample index
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::uint64_t next() { return mix(key_ + (++counter_) * kGolden); }

  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

}  // namespace pbgi::reference

#pragma once
#include <cstdint>

namespace macchia::geo {

// SplitMix64's finaliser: a fixed, platform-independent 64-bit mix. Used to
// derive independent streams and lattice hashes from the scene seed.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Seeded 2-D gradient (Perlin-style) noise at a point in lattice units; about [-1, 1].
double gradientNoise(std::uint64_t seed, double x, double y);

struct FbmParams {
  double scaleM = 1000.0; // wavelength of the first octave, metres
  int octaves = 6;
  double persistence = 0.5; // amplitude factor per octave
  double lacunarity = 2.0;  // frequency factor per octave
};

// Fractional Brownian motion at local metres (x, y), normalised to about [-1, 1].
double fbm(std::uint64_t seed, double xM, double yM, const FbmParams& p);

} // namespace macchia::geo

#include "geo/noise.hpp"

#include <cmath>

namespace macchia::geo {

namespace {
double fade(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// Gradient at a lattice point: one of 16 unit directions chosen by hash, so the
// result never depends on a library's trigonometry.
double lattice(std::uint64_t seed, std::int64_t ix, std::int64_t iy, double dx, double dy) {
  static constexpr double kDirs[16][2] = {
      {1, 0},  {0.92388, 0.38268},   {0.70711, 0.70711},   {0.38268, 0.92388},
      {0, 1},  {-0.38268, 0.92388},  {-0.70711, 0.70711},  {-0.92388, 0.38268},
      {-1, 0}, {-0.92388, -0.38268}, {-0.70711, -0.70711}, {-0.38268, -0.92388},
      {0, -1}, {0.38268, -0.92388},  {0.70711, -0.70711},  {0.92388, -0.38268}};
  const std::uint64_t h =
      mix64(seed ^ mix64(std::uint64_t(ix) * 0x9E3779B97F4A7C15ull + std::uint64_t(iy)));
  const double* g = kDirs[h & 15u];
  return g[0] * dx + g[1] * dy;
}
} // namespace

double gradientNoise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = std::int64_t(fx), iy = std::int64_t(fy);
  const double dx = x - fx, dy = y - fy;
  const double u = fade(dx), v = fade(dy);
  const double n00 = lattice(seed, ix, iy, dx, dy);
  const double n10 = lattice(seed, ix + 1, iy, dx - 1, dy);
  const double n01 = lattice(seed, ix, iy + 1, dx, dy - 1);
  const double n11 = lattice(seed, ix + 1, iy + 1, dx - 1, dy - 1);
  const double a = n00 + u * (n10 - n00), b = n01 + u * (n11 - n01);
  return 1.41421356 * (a + v * (b - a)); // 2-D Perlin peaks at ~0.707
}

double fbm(std::uint64_t seed, double xM, double yM, const FbmParams& p) {
  double sum = 0.0, norm = 0.0, amp = 1.0, freq = 1.0 / p.scaleM;
  for (int o = 0; o < p.octaves; ++o) {
    sum += amp * gradientNoise(mix64(seed + std::uint64_t(o)), xM * freq, yM * freq);
    norm += amp;
    amp *= p.persistence;
    freq *= p.lacunarity;
  }
  return norm > 0 ? sum / norm : 0.0;
}

} // namespace macchia::geo

#pragma once
// PCG32 (O'Neill): a fixed algorithm, so a seed gives the same numbers with
// every compiler and standard library (std::uniform_*_distribution would not).
#include "geo/noise.hpp"

#include <cstdint>

namespace macchia::scatter {

class Pcg32 {
public:
  explicit Pcg32(std::uint64_t seed, std::uint64_t stream = 0)
      : state_(0)
      , inc_((geo::mix64(stream) << 1u) | 1u) {
    next();
    state_ += geo::mix64(seed);
    next();
  }
  std::uint32_t next() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
    const auto rot = std::uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [0, 1) with 32 random bits.
  double uniform() { return next() * (1.0 / 4294967296.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
  std::uint64_t state_, inc_;
};

// One stream per (seed, stage, species/region, ...): mixed, never added, so
// (tile 1, 2) and (tile 2, 1) do not collide.
inline std::uint64_t streamOf(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                              std::uint64_t c = 0) {
  return geo::mix64(seed ^ geo::mix64(a ^ geo::mix64(b ^ geo::mix64(c + 0x51ED270B27ull))));
}

} // namespace macchia::scatter

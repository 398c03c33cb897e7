#pragma once
// The one sRGB transfer function (IEC 61966-2-1) every stage, export and shader
// uses: colours are stored sRGB-encoded and mixed in linear light. (The GLSL
// twin is srgbToLinear in render/shaders/common.glsl.)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace macchia::geo {

// 0..1 encoded -> 0..1 linear.
inline double srgbToLinear(double s) {
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}
// 0..1 linear -> 0..1 encoded.
inline double linearToSrgb(double l) {
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}
// A byte (0..255, encoded) -> 0..1 linear.
inline double srgb8ToLinear(double s255) {
  return srgbToLinear(s255 / 255.0);
}
// 0..1 linear (clamped) -> the nearest encoded byte.
inline std::uint8_t linearToSrgb8(double l) {
  return std::uint8_t(std::lround(255.0 * linearToSrgb(std::clamp(l, 0.0, 1.0))));
}

// linearToSrgb8 through a table of 16 K steps (within 0.2 levels): for loops
// over millions of texels.
class Srgb8Encoder {
public:
  static constexpr int kSteps = 16384;
  Srgb8Encoder()
      : table_(kSteps + 1) {
    for (int i = 0; i <= kSteps; ++i)
      table_[std::size_t(i)] = std::uint8_t(std::lround(linearToSrgb(double(i) / kSteps) * 255.0));
  }
  std::uint8_t operator()(double l) const {
    return table_[std::size_t(std::lround(std::clamp(l, 0.0, 1.0) * kSteps))];
  }

private:
  std::vector<std::uint8_t> table_;
};

} // namespace macchia::geo

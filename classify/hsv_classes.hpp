#pragma once
#include "classify/cover.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::classify {

// An inclusive range. For hue (degrees, 0..360) lo > hi wraps through 0°:
// [340, 20] holds 350° and 10°.
struct Range {
  double lo = 0.0, hi = 1.0;
};

// One HSV box: a colour matches when hue, saturation and value are all inside.
struct HsvBox {
  Range hue{0.0, 360.0};
  Range sat{0.0, 1.0};
  Range val{0.0, 1.0};
  bool contains(double hDeg, double s, double v) const;
};

struct ClassDef {
  std::string name;
  Cover cover = Cover::Bare;
  std::vector<HsvBox> boxes; // any box matches; classes are tried in order
  std::array<std::uint8_t, 3> colour{};
  bool ownBox = false; // boxes[0] is written in the class's own table (not in [[ranges]])
};

// Value of a class map cell with no image data: never classified, never counted.
inline constexpr std::uint8_t kNoClass = 255;
inline constexpr int kMaxClasses = 254;

struct ClassSet {
  std::vector<ClassDef> classes;
  int fallback = 0; // index of the class for colours no rule matches
};

} // namespace macchia::classify

#pragma once
#include "classify/haze.hpp"
#include "classify/hsv_classes.hpp"
#include "geo/grid.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace macchia::classify {

// HSV classification as a table lookup per pixel: the class of every 24-bit
// colour is decided once, through OpenCV's float RGB->HSV conversion, and the
// per-channel haze correction is folded into the index. The table has two
// levels so that it stays in cache on any image (the flat 16 MB table missed
// cache on every pixel of a high-entropy image): a 64 KB top level over
// 8x8x8 cubes of colours, 89 % of which hold one class for the sample's
// classes and share that class's row of the second level.
class Classifier {
public:
  explicit Classifier(const ClassSet& classes);
  // The class of one (already corrected) colour.
  std::uint8_t classOf(geo::Rgb8 c) const { return lookup(index(c.r, c.g, c.b)); }
  // Classifies an image; pixels with valid == 0 become kNoClass.
  geo::Grid<std::uint8_t> classify(const geo::Grid<geo::Rgb8>& rgb,
                                   const geo::Grid<std::uint8_t>* valid,
                                   const HazeCorrection* haze) const;
  // The same into an existing grid of rgb's geometry (no allocation).
  void classifyInto(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid,
                    const HazeCorrection* haze, geo::Grid<std::uint8_t>& out) const;
  const ClassSet& classes() const { return classes_; }

private:
  // Colours in Morton (bit-interleaved) order: a cube of 8x8x8 similar
  // colours is 512 consecutive indices.
  static std::uint32_t spread(std::uint32_t v) {
    std::uint32_t x = v;
    x = (x | (x << 8)) & 0x0300F00Fu;
    x = (x | (x << 4)) & 0x030C30C3u;
    x = (x | (x << 2)) & 0x09249249u;
    return x;
  }
  static std::uint32_t index(std::uint32_t r, std::uint32_t g, std::uint32_t b) {
    return (spread(r) << 2) | (spread(g) << 1) | spread(b);
  }
  static constexpr int kCubeBits = 9; // 8^3 colours a cube
  static constexpr std::uint32_t kCubeMask = (1u << kCubeBits) - 1;
  std::uint8_t lookup(std::uint32_t i) const {
    return leaves_[(std::uint32_t(top_[i >> kCubeBits]) << kCubeBits) | (i & kCubeMask)];
  }
  ClassSet classes_;
  // top_[i >> 9]: the row of leaves_ holding cube i >> 9's 512 classes. The
  // uniform cubes of one class share one row (hot in L1); 32,768 cubes, so a
  // 16-bit row number always suffices.
  std::vector<std::uint16_t> top_;
  std::vector<std::uint8_t> leaves_;
};

// Fraction of valid pixels per class (sums to 1 when any pixel is valid).
std::vector<double> classFractions(const geo::Grid<std::uint8_t>& classMap, int classCount);

} // namespace macchia::classify

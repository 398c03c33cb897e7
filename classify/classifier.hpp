#pragma once
#include "classify/haze.hpp"
#include "classify/hsv_classes.hpp"
#include "geo/grid.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace macchia::classify {

// HSV classification as one table lookup per pixel: the class of every 24-bit
// colour is decided once, through OpenCV's float RGB->HSV conversion, and the
// per-channel haze correction is folded into the index.
class Classifier {
public:
  explicit Classifier(const ClassSet& classes);
  // The class of one (already corrected) colour.
  std::uint8_t classOf(geo::Rgb8 c) const { return lut_[index(c.r, c.g, c.b)]; }
  // Classifies an image; pixels with valid == 0 become kNoClass.
  geo::Grid<std::uint8_t> classify(const geo::Grid<geo::Rgb8>& rgb,
                                   const geo::Grid<std::uint8_t>* valid,
                                   const HazeCorrection* haze) const;
  // The same into an existing grid of rgb's geometry (no allocation).
  void classifyInto(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid,
                    const HazeCorrection* haze, geo::Grid<std::uint8_t>& out) const;
  const ClassSet& classes() const { return classes_; }

private:
  // Colours in Morton (bit-interleaved) order: similar colours share cache
  // lines, which makes the 16 MB table about as fast as a small one on real images.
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
  ClassSet classes_;
  std::vector<std::uint8_t> lut_; // 2^24 entries
};

// Fraction of valid pixels per class (sums to 1 when any pixel is valid).
std::vector<double> classFractions(const geo::Grid<std::uint8_t>& classMap, int classCount);

} // namespace macchia::classify

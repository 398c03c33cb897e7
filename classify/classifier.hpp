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
// classes and share that class's row of the second level. Where the CPU has
// AVX2 and the haze correction is a saturating subtraction (as
// estimateHaze's always is), the indices of eight pixels are computed at once.
class Classifier {
public:
  // Which row kernel classifyInto uses; every one gives the same classes.
  enum class Kernel { best, portable };

  explicit Classifier(const ClassSet& classes);
  // The class of one (already corrected) colour.
  std::uint8_t classOf(geo::Rgb8 c) const {
    return lookup(keyPart(0, c.r) | keyPart(1, c.g) | keyPart(2, c.b));
  }
  // Classifies an image; pixels with valid == 0 become kNoClass.
  geo::Grid<std::uint8_t> classify(const geo::Grid<geo::Rgb8>& rgb,
                                   const geo::Grid<std::uint8_t>* valid,
                                   const HazeCorrection* haze) const;
  // The same into an existing grid of rgb's geometry (no allocation).
  void classifyInto(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid,
                    const HazeCorrection* haze, geo::Grid<std::uint8_t>& out,
                    Kernel kernel = Kernel::best) const;
  const ClassSet& classes() const { return classes_; }
  // Whether Kernel::best runs the AVX2 kernel on this CPU.
  static bool simdAvailable();

private:
  // A colour's key: its cube (r>>3, g>>3, b>>3) in the low 15 bits, its place
  // in the cube (r&7, g&7, b&7) from bit 16. Each channel's part is OR-ed in.
  static constexpr std::uint32_t keyPart(int channel, std::uint32_t v) {
    constexpr int cubeShift[3] = {10, 5, 0}, placeShift[3] = {6, 3, 0};
    return (v >> 3) << cubeShift[channel] | (v & 7) << placeShift[channel] << 16;
  }
  static constexpr int kCubeBits = 9; // 8^3 colours a cube
  std::uint8_t lookup(std::uint32_t key) const {
    return leaves_[(std::uint32_t(top_[key & 0xFFFF]) << kCubeBits) | key >> 16];
  }
  ClassSet classes_;
  // top_[cube]: the row of leaves_ holding that cube's 512 classes. The
  // uniform cubes of one class share one row (hot in L1); 32,768 cubes, so a
  // 16-bit row number always suffices.
  std::vector<std::uint16_t> top_;
  std::vector<std::uint8_t> leaves_;
};

// Fraction of valid pixels per class (sums to 1 when any pixel is valid).
std::vector<double> classFractions(const geo::Grid<std::uint8_t>& classMap, int classCount);

} // namespace macchia::classify

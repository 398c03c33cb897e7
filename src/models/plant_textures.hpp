#pragma once
// Procedural textures of the plants: leaf cards (a twig with its leaves,
// needles or scales, cut out by alpha), tileable bark, and grass billboards.
#include "io/image_file.hpp"

#include <array>
#include <cstdint>

namespace macchia::models {

enum class LeafStyle { Needles, Scales, Broad, Narrow, Pinnate, Small };
enum class BarkStyle { Plates, Fissured, Smooth, Fibrous };

struct TextureStyle {
  LeafStyle leaf = LeafStyle::Broad;
  double leafLengthPx = 12, leafWidthPx = 6; // of one leaf on the 128 px card
  std::array<std::uint8_t, 3> leafColour{60, 84, 44}, leafColour2{80, 100, 56}; // sRGB
  BarkStyle bark = BarkStyle::Fissured;
  std::array<std::uint8_t, 3> barkColour{110, 96, 80};
  // Fruit or flowers dotted over the cards (none: alpha 0).
  std::array<std::uint8_t, 4> dots{0, 0, 0, 0};
};

inline constexpr int kPlantTextureSize = 128;

// RGBA, kPlantTextureSize square; the twig is attached at the bottom (v = 1).
io::Image8 makeLeafTexture(const TextureStyle& style, std::uint64_t seed);
// RGBA (opaque), tiling in both directions: u round the stem, v along it.
io::Image8 makeBarkTexture(const TextureStyle& style, std::uint64_t seed);

} // namespace macchia::models

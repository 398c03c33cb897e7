#pragma once
#include "geo/grid.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::texturing {

// A ground texture: tileable RGB pixels and its last-mipmap (mean) colour,
// averaged in linear light as the GPU's sRGB mipmaps average.
struct Texture {
  std::string name;
  int width = 0, height = 0;
  std::vector<geo::Rgb8> pixels;    // row-major, sRGB
  std::array<double, 3> meanSrgb{}; // 0..255
  int mipLevels = 0;                // down to 1 x 1
};

// The project's procedural Mediterranean set: no downloads.
enum class Procedural {
  Limestone,   // pale karst rock with cracks and lichen
  TerraRossa,  // the red Mediterranean soil with small stones
  DryGrass,    // summer straw
  GreenGrass,  // winter/spring grass
  BeachSand,   // pale sand with ripples
  Pebbles,     // rounded shingle of a cove
  MaquisLitter // leaf litter and twigs under the shrubs
};

std::vector<std::string> proceduralNames();
bool proceduralFromName(const std::string& name, Procedural& out);

// A tileable square texture of `size` pixels (a power of two), deterministic for a seed.
Texture makeProcedural(Procedural kind, const std::string& name, int size, std::uint64_t seed);

// A user texture from a PNG/JPEG (OpenImageIO). Throws InputError naming the file.
Texture loadTexture(const std::string& path, const std::string& name);

// The mip chain of a texture down to 1 x 1 (OpenImageIO box filter in linear
// light); fills meanSrgb and mipLevels.
void computeMeanColour(Texture& t);

// Multiplies the texture's colours by `tint` per channel, in linear light
// (one procedural texture, several looks), and updates its mean colour.
void applyTint(Texture& t, const std::array<double, 3>& tint);

} // namespace macchia::texturing

namespace macchia {
// At most this many ground textures: splat maps hold four each, and the
// renderer binds them as one array.
inline constexpr int kMaxTextures = 32;
} // namespace macchia

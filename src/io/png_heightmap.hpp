#pragma once
// A PNG heightmap's first channel as 16-bit values, through libpng alone.
// `macchia mesh` reads its heightmaps here so that the mesh program
// (macchia-mesh) loads no OpenImageIO (260 shared objects, ~0.4 s before
// main); the values equal io::readImage16's channel 0 (tested), 8-bit samples
// scaled by 257 as OpenImageIO does.
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::io {

struct PngHeightmap {
  int width = 0, height = 0;
  std::vector<std::uint16_t> values; // row-major, row 0 at the top
};

// Throws InputError naming the file for anything that is not a readable PNG
// of at most maxValues samples.
PngHeightmap readPngHeightmap(const std::string& path, double maxValues);

} // namespace macchia::io

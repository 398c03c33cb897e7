#pragma once
// 8-bit PNG encoding through libpng. The bytes are those OpenImageIO's PNG
// writer gives for the same pixels (zlib level 6, an oFFs chunk at 0,0,
// libpng's adaptive row filters; tested), so outputs did not change when this
// replaced it. Faster on large images: libpng's per-row filter choice (the
// minimum sum of absolute differences over five filters) is made for all
// rows in parallel first, and libpng then applies only the chosen filter.
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::io {

// channels 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA, straight alpha);
// pixels row-major, interleaved, row 0 at the top.
std::vector<std::uint8_t> encodePng(int width, int height, int channels,
                                    const std::uint8_t* pixels);
// encodePng, written with every write checked (geo::writeWholeFile).
void writePng(const std::string& path, int width, int height, int channels,
              const std::uint8_t* pixels);

} // namespace macchia::io

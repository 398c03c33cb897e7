#pragma once
// Image files (PNG, JPEG, ...) through OpenImageIO. Georeferenced rasters go
// through geo/ (GDAL) instead.
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::io {

struct Image8 {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels; // row-major, interleaved, row 0 at the top
  std::uint8_t* at(int x, int y) { return pixels.data() + (std::size_t(y) * width + x) * channels; }
  const std::uint8_t* at(int x, int y) const {
    return pixels.data() + (std::size_t(y) * width + x) * channels;
  }
};

struct Image16 {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint16_t> pixels;
};

// Writes 8-bit pixels; the format follows the extension. Throws InputError on failure.
void writeImage(const std::string& path, const Image8& image);
void writeImage(const std::string& path, int width, int height, int channels,
                const std::uint8_t* pixels);
// Encodes 8-bit pixels as a PNG in memory (for embedding, e.g. in glTF);
// io/png_file.hpp has the same for raw pixels.
std::vector<std::uint8_t> encodePng(const Image8& image);
struct ImageSize {
  int width = 0, height = 0;
};
// The size from the header alone.
ImageSize imageSize(const std::string& path);
// Reads any image as 8-bit (integer data scaled by OIIO) with its channel count.
Image8 readImage8(const std::string& path);
// Each `factor` x `factor` block of pixels averaged into one (OpenCV's area
// resampling); the last partial blocks with their edge pixels repeated.
Image8 shrinkImage(const Image8& image, int factor);
// Reads an image keeping 16-bit integer values as they are (heightmaps).
// Both read only regular files, of at most 2^30 values.
Image16 readImage16(const std::string& path);

} // namespace macchia::io

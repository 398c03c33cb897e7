#include "geo/colour_space.hpp"
#include "geo/error.hpp"
#include "texturing/texture.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <algorithm>
#include <cmath>
#include <filesystem>

namespace macchia::texturing {

void computeMeanColour(Texture& t) {
  OIIO::ImageSpec spec(t.width, t.height, 3, OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf src(spec, t.pixels.data());
  OIIO::ImageBuf level = OIIO::ImageBufAlgo::colorconvert(src, "sRGB", "linear");
  int levels = 1, w = t.width, h = t.height;
  while (w > 1 || h > 1) {
    w = std::max(1, w / 2), h = std::max(1, h / 2);
    level = OIIO::ImageBufAlgo::resize(level, "box", 0.0f, OIIO::ROI(0, w, 0, h, 0, 1, 0, 3));
    ++levels;
  }
  float lin[3];
  level.getpixel(0, 0, lin, 3);
  for (int c = 0; c < 3; ++c) {
    t.meanSrgb[c] = 255.0 * geo::linearToSrgb(std::clamp(double(lin[c]), 0.0, 1.0));
  }
  t.mipLevels = levels;
}

void applyTint(Texture& t, const std::array<double, 3>& tint) {
  if (tint == std::array<double, 3>{1.0, 1.0, 1.0}) return;
  std::array<std::array<std::uint8_t, 256>, 3> lut{};
  for (int c = 0; c < 3; ++c)
    for (int v = 0; v < 256; ++v)
      lut[c][v] = geo::linearToSrgb8(geo::srgb8ToLinear(v) * tint[c]);
  for (geo::Rgb8& p : t.pixels)
    p = {lut[0][p.r], lut[1][p.g], lut[2][p.b]};
  computeMeanColour(t);
}

Texture loadTexture(const std::string& path, const std::string& name) {
  if (!std::filesystem::exists(path))
    throw InputError("texture " + name + ": file not found: " + path);
  OIIO::ImageBuf in(path);
  if (!in.read(0, 0, true, OIIO::TypeDesc::UINT8))
    throw InputError("texture " + name + ": cannot read " + path + " (" + in.geterror() + ")");
  const OIIO::ImageSpec& s = in.spec();
  if (s.nchannels < 3)
    throw InputError("texture " + name + ": " + path + " has " + std::to_string(s.nchannels) +
                     " channel(s), expected RGB");
  Texture t;
  t.name = name;
  t.width = s.width;
  t.height = s.height;
  t.pixels.resize(std::size_t(s.width) * s.height);
  std::vector<std::uint8_t> buf(std::size_t(s.width) * s.height * s.nchannels);
  in.get_pixels(OIIO::ROI(0, s.width, 0, s.height, 0, 1, 0, s.nchannels), OIIO::TypeDesc::UINT8,
                buf.data());
  for (std::size_t i = 0; i < t.pixels.size(); ++i)
    t.pixels[i] = {buf[i * s.nchannels], buf[i * s.nchannels + 1], buf[i * s.nchannels + 2]};
  computeMeanColour(t);
  return t;
}

} // namespace macchia::texturing

#include "pipeline/previews.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace macchia {

namespace {
struct Stop {
  double h;
  std::array<double, 3> rgb;
};
// A Mediterranean hypsometric ramp: coastal plain, olive hills, garrigue, bare tops.
constexpr Stop kRamp[] = {{0, {196, 205, 150}},   {50, {150, 176, 108}},  {150, {122, 150, 88}},
                          {300, {170, 152, 104}}, {600, {160, 130, 100}}, {1200, {215, 205, 195}},
                          {2500, {250, 250, 250}}};

std::array<double, 3> tint(double h) {
  if (h <= kRamp[0].h) return kRamp[0].rgb;
  for (std::size_t i = 1; i < std::size(kRamp); ++i)
    if (h <= kRamp[i].h) {
      const double t = (h - kRamp[i - 1].h) / (kRamp[i].h - kRamp[i - 1].h);
      std::array<double, 3> c;
      for (int k = 0; k < 3; ++k)
        c[k] = kRamp[i - 1].rgb[k] + t * (kRamp[i].rgb[k] - kRamp[i - 1].rgb[k]);
      return c;
    }
  return kRamp[std::size(kRamp) - 1].rgb;
}
} // namespace

io::Image8 reliefPreview(const geo::Grid<float>& z, const geo::Grid<std::uint8_t>& shade,
                         double seaLevelM, const geo::Grid<std::uint8_t>* sea) {
  io::Image8 img{z.width(), z.height(), 3, {}};
  img.pixels.resize(std::size_t(z.width()) * z.height() * 3);
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c) {
      const double h = z(c, r);
      std::uint8_t* p = img.at(c, r);
      if (sea ? (*sea)(c, r) != 0 : h <= seaLevelM) {
        p[0] = 38, p[1] = 92, p[2] = 148;
        continue;
      }
      const auto col = tint(std::max(0.0, h - seaLevelM));
      const double s = 0.35 + 0.65 * shade(c, r) / 255.0;
      for (int k = 0; k < 3; ++k)
        p[k] = std::uint8_t(std::clamp(col[k] * s, 0.0, 255.0));
    }
  return img;
}

io::Image8 rgbImage(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid) {
  io::Image8 img{rgb.width(), rgb.height(), 3, {}};
  img.pixels.resize(std::size_t(rgb.width()) * rgb.height() * 3);
  for (int r = 0; r < rgb.height(); ++r)
    for (int c = 0; c < rgb.width(); ++c) {
      std::uint8_t* p = img.at(c, r);
      if (valid && !(*valid)(c, r)) {
        p[0] = 255, p[1] = 0, p[2] = 255; // nodata shows magenta
        continue;
      }
      const geo::Rgb8 v = rgb(c, r);
      p[0] = v.r, p[1] = v.g, p[2] = v.b;
    }
  return img;
}

} // namespace macchia

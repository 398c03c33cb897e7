#include "geo/rgb_image.hpp"

#include "geo/error.hpp"
#include "geo/gdal_util.hpp"

#include <algorithm>
#include <cmath>
#include <gdal.h>
#include <stdexcept>

namespace macchia::geo {

RgbImage toRgbImage(const std::vector<Grid<float>>& bands, double lo, double hi) {
  RgbImage img{Grid<Rgb8>(bands.at(0).spec()), Grid<std::uint8_t>(bands[0].spec(), 0), 0, {}};
  auto byte = [lo, hi](float v) {
    const double t = (double(v) - lo) / (hi - lo);
    return std::uint8_t(std::clamp(std::lround(t * 255.0), 0l, 255l));
  };
  const std::size_t n = img.rgb.values().size();
  for (std::size_t i = 0; i < n; ++i) {
    const float r = bands[0].values()[i], g = bands[1].values()[i], b = bands[2].values()[i];
    if (std::isnan(r) || std::isnan(g) || std::isnan(b)) continue;
    img.rgb.values()[i] = {byte(r), byte(g), byte(b)};
    img.valid.values()[i] = 1;
    ++img.validPixels;
  }
  return img;
}

RgbImage readNativeRgb(const RasterSource& source, const std::vector<int>& bands, double lo,
                       double hi) {
  if (bands.size() != 3) throw std::invalid_argument("readNativeRgb: three bands");
  auto* ds = static_cast<GDALDatasetH>(source.gdalHandle());
  const GridSpec spec{source.width(), source.height(), 0.0, double(source.height()), 1.0};
  RgbImage img{Grid<Rgb8>(spec), Grid<std::uint8_t>(spec, 0), 0, {}};
  constexpr int kRows = 256;
  std::vector<Grid<float>> block;
  for (int r0 = 0; r0 < spec.height; r0 += kRows) {
    const int rows = std::min(kRows, spec.height - r0);
    const GridSpec part{spec.width, rows, 0.0, double(rows), 1.0};
    block.clear();
    for (int b : bands) {
      Grid<float> g(part);
      detail::check(GDALRasterIO(GDALGetRasterBand(ds, b), GF_Read, 0, r0, spec.width, rows,
                                 g.values().data(), spec.width, rows, GDT_Float32, 0, 0),
                    "read: " + source.paths()[0] + " band " + std::to_string(b));
      const auto nd = source.nodata(b);
      if (nd)
        for (float& v : g.values())
          if (double(v) == *nd) v = std::numeric_limits<float>::quiet_NaN();
      block.push_back(std::move(g));
    }
    // As readNativeBands: nodata only where every band is; then to bytes.
    const std::size_t n = part.cells();
    for (std::size_t i = 0; i < n; ++i) {
      bool all = true, any = false;
      for (const auto& g : block) {
        const bool isNan = std::isnan(g.values()[i]);
        all = all && isNan;
        any = any || isNan;
      }
      if (any && !all)
        for (auto& g : block)
          if (std::isnan(g.values()[i])) g.values()[i] = 0.0f;
    }
    const RgbImage piece = toRgbImage(block, lo, hi);
    const std::size_t at = std::size_t(r0) * std::size_t(spec.width);
    std::copy(piece.rgb.values().begin(), piece.rgb.values().end(),
              img.rgb.values().begin() + std::ptrdiff_t(at));
    std::copy(piece.valid.values().begin(), piece.valid.values().end(),
              img.valid.values().begin() + std::ptrdiff_t(at));
    img.validPixels += piece.validPixels;
  }
  return img;
}

std::vector<Grid<float>> readNativeBands(const RasterSource& source,
                                         const std::vector<int>& bands) {
  auto* ds = static_cast<GDALDatasetH>(source.gdalHandle());
  const GridSpec spec{source.width(), source.height(), 0.0, double(source.height()), 1.0};
  std::vector<Grid<float>> out;
  for (int b : bands) {
    Grid<float> g(spec);
    detail::check(GDALRasterIO(GDALGetRasterBand(ds, b), GF_Read, 0, 0, spec.width, spec.height,
                               g.values().data(), spec.width, spec.height, GDT_Float32, 0, 0),
                  "read: " + source.paths()[0] + " band " + std::to_string(b));
    const auto nd = source.nodata(b);
    if (nd)
      for (float& v : g.values())
        if (double(v) == *nd) v = std::numeric_limits<float>::quiet_NaN();
    out.push_back(std::move(g));
  }
  // One unified mask: a pixel is nodata only where every band is (as in the warp).
  const std::size_t n = spec.cells();
  for (std::size_t i = 0; i < n; ++i) {
    bool all = true, any = false;
    for (const auto& g : out) {
      const bool isNan = std::isnan(g.values()[i]);
      all = all && isNan;
      any = any || isNan;
    }
    if (any && !all)
      for (auto& g : out)
        if (std::isnan(g.values()[i])) g.values()[i] = 0.0f;
  }
  return out;
}

} // namespace macchia::geo

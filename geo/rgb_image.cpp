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

namespace {
// Rows r0 .. r0 + rows of a band as floats, NaN at its nodata value.
Grid<float> readBandRows(const RasterSource& source, int band, int r0, int rows) {
  auto* ds = static_cast<GDALDatasetH>(source.gdalHandle());
  Grid<float> g(GridSpec{source.width(), rows, 0.0, double(rows), 1.0});
  detail::check(GDALRasterIO(GDALGetRasterBand(ds, band), GF_Read, 0, r0, source.width(), rows,
                             g.values().data(), source.width(), rows, GDT_Float32, 0, 0),
                "read: " + source.paths()[0] + " band " + std::to_string(band));
  const auto nd = source.nodata(band);
  if (nd)
    for (float& v : g.values())
      if (double(v) == *nd) v = std::numeric_limits<float>::quiet_NaN();
  return g;
}

// One unified mask: a pixel is nodata only where every band is (as in the warp).
void unifyNodata(std::vector<Grid<float>>& bands) {
  const std::size_t n = bands.empty() ? 0 : bands[0].values().size();
  for (std::size_t i = 0; i < n; ++i) {
    bool all = true, any = false;
    for (const auto& g : bands) {
      const bool isNan = std::isnan(g.values()[i]);
      all = all && isNan;
      any = any || isNan;
    }
    if (any && !all)
      for (auto& g : bands)
        if (std::isnan(g.values()[i])) g.values()[i] = 0.0f;
  }
}
} // namespace

RgbImage readNativeRgb(const RasterSource& source, const std::vector<int>& bands, double lo,
                       double hi) {
  if (bands.size() != 3) throw std::invalid_argument("readNativeRgb: three bands");
  const GridSpec spec{source.width(), source.height(), 0.0, double(source.height()), 1.0};
  RgbImage img{Grid<Rgb8>(spec), Grid<std::uint8_t>(spec, 0), 0, {}};
  constexpr int kRows = 256;
  std::vector<Grid<float>> block;
  for (int r0 = 0; r0 < spec.height; r0 += kRows) {
    const int rows = std::min(kRows, spec.height - r0);
    block.clear();
    for (int b : bands)
      block.push_back(readBandRows(source, b, r0, rows));
    unifyNodata(block);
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
  std::vector<Grid<float>> out;
  for (int b : bands)
    out.push_back(readBandRows(source, b, 0, source.height()));
  unifyNodata(out);
  return out;
}

} // namespace macchia::geo

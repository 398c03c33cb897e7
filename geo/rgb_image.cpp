#include "geo/rgb_image.hpp"

#include "geo/error.hpp"
#include "geo/gdal_util.hpp"

#include <algorithm>
#include <array>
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

namespace {
// 8-bit bands taken as they are (0..255): GDAL writes them straight into the
// packed RGB grid, and only the nodata rule of the float path is applied
// (nodata where every band is; a band's own nodata reads 0 elsewhere). Equal
// to toRgbImage over the floats (tested), at a fraction of the memory traffic.
RgbImage readByteRgb(const RasterSource& source, const std::vector<int>& bands,
                     const GridSpec& spec) {
  std::array<int, 3> nd{-1, -1, -1}; // a byte's nodata value, or -1 (none any byte can equal)
  bool anyNodata = false;
  for (int k = 0; k < 3; ++k)
    if (const auto v = source.nodata(bands[std::size_t(k)]);
        v && *v >= 0 && *v <= 255 && double(int(*v)) == *v)
      nd[std::size_t(k)] = int(*v), anyNodata = true;
  RgbImage img{Grid<Rgb8>(spec), Grid<std::uint8_t>(spec, anyNodata ? 0 : 1), 0, {}};
  auto* ds = static_cast<GDALDatasetH>(source.gdalHandle());
  int bandMap[3] = {bands[0], bands[1], bands[2]};
  const int w = spec.width;
  constexpr int kRows = 256;
  for (int r0 = 0; r0 < spec.height; r0 += kRows) {
    const int rows = std::min(kRows, spec.height - r0);
    Rgb8* at = img.rgb.row(r0);
    detail::check(GDALDatasetRasterIO(ds, GF_Read, 0, r0, w, rows, at, w, rows, GDT_Byte, 3,
                                      bandMap, 3, std::ptrdiff_t(3) * w, 1),
                  "read: " + source.paths()[0] + " bands " + std::to_string(bands[0]) + "," +
                      std::to_string(bands[1]) + "," + std::to_string(bands[2]));
    if (!anyNodata) continue;
    std::uint8_t* valid = img.valid.row(r0);
    const std::size_t n = std::size_t(rows) * std::size_t(w);
    for (std::size_t i = 0; i < n; ++i) {
      Rgb8& p = at[i];
      const bool r = p.r == nd[0], g = p.g == nd[1], b = p.b == nd[2];
      if (r && g && b) {
        p = {};
        continue;
      }
      if (r) p.r = 0;
      if (g) p.g = 0;
      if (b) p.b = 0;
      valid[i] = 1;
    }
  }
  img.validPixels =
      anyNodata ? std::size_t(std::count(img.valid.values().begin(), img.valid.values().end(), 1))
                : spec.cells();
  return img;
}
} // namespace

RgbImage readNativeRgb(const RasterSource& source, const std::vector<int>& bands, double lo,
                       double hi) {
  if (bands.size() != 3) throw std::invalid_argument("readNativeRgb: three bands");
  const GridSpec spec{source.width(), source.height(), 0.0, double(source.height()), 1.0};
  if (lo == 0.0 && hi == 255.0 && source.isByte(bands[0]) && source.isByte(bands[1]) &&
      source.isByte(bands[2]))
    return readByteRgb(source, bands, spec);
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

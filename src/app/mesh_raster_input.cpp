// `macchia mesh` on a GDAL raster (GeoTIFF, .hgt, ...) in metres: only
// macchia-app links GDAL, so macchia-mesh runs it for these.
#include "app/commands.hpp"
#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "geo/rgb_image.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::app {

namespace {
// At most 2^28 samples (1 GiB of floats), as for PNGs.
constexpr double kMaxRasterSamples = double(1u << 28);
// Heights beyond the deepest trench and the highest peak are not terrain.
constexpr double kMaxAbsHeightM = 12000.0;
} // namespace

geo::Grid<float> loadRasterHeightmap(const std::string& path, double cellM) {
  geo::SourceOptions o;
  o.what = "mesh";
  o.boundsLonLat = geo::LonLatBox{0, 0, 1, 1}; // georeferencing is not needed
  const geo::RasterSource src = geo::RasterSource::open(path, o);
  if (double(src.width()) * src.height() > kMaxRasterSamples)
    throw InputError("mesh: " + path + " is " + shownNumber(src.width()) + " x " +
                     shownNumber(src.height()) + " samples, over the limit of 2^28");
  auto bands = geo::readNativeBands(src, {1});
  const geo::GridSpec s{src.width(), src.height(), -0.5 * cellM, (src.height() - 0.5) * cellM,
                        cellM};
  geo::Grid<float> g(s);
  std::copy(bands[0].values().begin(), bands[0].values().end(), g.values().begin());
  std::size_t implausible = 0;
  for (float v : g.values()) {
    if (std::isnan(v)) throw InputError("mesh: " + path + " has nodata samples; fill them first");
    implausible += !(std::abs(v) <= kMaxAbsHeightM);
  }
  if (implausible)
    throw InputError("mesh: " + path + " has " + std::to_string(implausible) +
                     " samples beyond +-12000 m (a nodata value read as a height?)");
  return g;
}

} // namespace macchia::app

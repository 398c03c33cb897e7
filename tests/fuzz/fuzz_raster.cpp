// Raster opening and georeferencing on GDAL's in-memory files: any bytes as a
// DEM (under the names of the formats we read), through the allow-list of
// drivers, the warp, the nodata resolution and the terrain parameters.
#include "fuzz_support.hpp"
#include "geo/raster_source.hpp"
#include "scene/scene.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/georeference.hpp"

#include <cpl_vsi.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kNames[] = {"dem.tif", "dem.asc", "N32E034.hgt", "dem.png",
                                 "dem.vrt", "dem.img", "dem.bil",     "dem.xyz"};
  const std::string path = std::string("/vsimem/fuzz/") + kNames[data[0] % 8];
  VSILFILE* f = VSIFileFromMemBuffer(path.c_str(), const_cast<GByte*>(data + 1), size - 1, FALSE);
  VSIFCloseL(f);
  macchia::fuzz::expectCleanAnswer([&] {
    macchia::geo::initGdal();
    macchia::GeoreferenceOptions o;
    o.fileLabel = "fuzz.toml";
    macchia::RasterInput in;
    in.paths = {path};
    in.pathsAsWritten = {path};
    in.bands = {1};
    in.options.what = "fuzz dem";
    o.dem = in;
    o.limits.maxCells = 200'000; // keep one run cheap; a bigger grid is refused cleanly
    o.limits.maxImagePixels = 200'000;
    macchia::Georeferencer g(o);
    macchia::Georeferenced geo = g.run();
    macchia::resolveDem(macchia::DemOptions{}, geo, std::nullopt);
  });
  VSIUnlink(path.c_str());
  return 0;
}

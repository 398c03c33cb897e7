#include "support/osm_support.hpp"

#include "support/test_support.hpp"

#include <cmath>
#include <stdexcept>

namespace macchia::test {

int ByteRaster::at(double x, double y) const {
  const int c = int(std::floor((x - gt[0]) / gt[1])), r = int(std::floor((y - gt[3]) / gt[5]));
  return c < 0 || r < 0 || c >= w || r >= h ? -1 : v[std::size_t(r) * std::size_t(w) + c];
}

ByteRaster readByteRaster(const std::filesystem::path& tif) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(tif.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("cannot open " + tif.string());
  ByteRaster g;
  g.w = ds->GetRasterXSize(), g.h = ds->GetRasterYSize();
  ds->GetGeoTransform(g.gt);
  g.v.resize(std::size_t(g.w) * std::size_t(g.h));
  if (ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, g.w, g.h, g.v.data(), g.w, g.h, GDT_Byte, 0,
                                     0) != CE_None)
    throw std::runtime_error("cannot read " + tif.string());
  for (char** c = ds->GetRasterBand(1)->GetCategoryNames(); c && *c; ++c)
    g.names.emplace_back(*c);
  if (!ds->GetSpatialRef()) throw std::runtime_error(tif.string() + " has no CRS");
  g.srs = *ds->GetSpatialRef();
  g.srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return g;
}

std::filesystem::path monacoExtract() {
  return sourceDir() / "data_samples/monaco_osm/monaco.osm.pbf";
}

std::unique_ptr<GDALDataset> openExtract(const std::filesystem::path& osm) {
  GDALAllRegister();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(osm.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  CPLPopErrorHandler();
  if (!ds) throw std::runtime_error("cannot open " + osm.string());
  return ds;
}

} // namespace macchia::test

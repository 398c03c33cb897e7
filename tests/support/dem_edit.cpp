#include "support/dem_edit.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <stdexcept>

namespace macchia::test {

namespace fs = std::filesystem;

double EditableDem::cellAreaM2() const {
  OGRSpatialReference srs;
  srs.importFromWkt(wkt.c_str());
  if (!srs.IsGeographic()) return std::abs(gt[1] * gt[5]);
  const double lat = (gt[3] + 0.5 * h * gt[5]) * M_PI / 180.0;
  const double m = 6371008.8 * M_PI / 180.0; // metres a degree on the mean sphere
  return std::abs(gt[1] * m * std::cos(lat) * gt[5] * m);
}

std::size_t EditableDem::cellsAbove(float level) const {
  std::size_t n = 0;
  for (const float v : z)
    n += v != kEditNodata && v > level;
  return n;
}

EditableDem EditableDem::crop(int c0, int r0, int c1, int r1) const {
  EditableDem o;
  o.w = c1 - c0, o.h = r1 - r0;
  o.wkt = wkt;
  std::copy(gt, gt + 6, o.gt);
  o.gt[0] = gt[0] + c0 * gt[1];
  o.gt[3] = gt[3] + r0 * gt[5];
  o.z.reserve(std::size_t(o.w) * std::size_t(o.h));
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c)
      o.z.push_back(at(c, r));
  return o;
}

EditableDem readDem(const fs::path& file) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("readDem: cannot open " + file.string());
  EditableDem d;
  d.w = ds->GetRasterXSize(), d.h = ds->GetRasterYSize();
  d.z.resize(std::size_t(d.w) * std::size_t(d.h));
  GDALRasterBand* b = ds->GetRasterBand(1);
  if (b->RasterIO(GF_Read, 0, 0, d.w, d.h, d.z.data(), d.w, d.h, GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("readDem: cannot read " + file.string());
  int has = 0;
  const double nd = b->GetNoDataValue(&has);
  if (has)
    for (float& v : d.z)
      if (v == float(nd)) v = kEditNodata;
  ds->GetGeoTransform(d.gt);
  d.wkt = ds->GetProjectionRef();
  return d;
}

fs::path writeDem(const EditableDem& d, const fs::path& file, std::optional<float> nodata) {
  GDALAllRegister();
  fs::create_directories(file.parent_path());
  auto* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> ds(drv->Create(file.c_str(), d.w, d.h, 1, GDT_Float32, nullptr));
  if (!ds) throw std::runtime_error("writeDem: cannot create " + file.string());
  double gt[6];
  std::copy(d.gt, d.gt + 6, gt);
  ds->SetGeoTransform(gt);
  ds->SetProjection(d.wkt.c_str());
  if (nodata) ds->GetRasterBand(1)->SetNoDataValue(*nodata);
  if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, d.w, d.h, const_cast<float*>(d.z.data()), d.w,
                                     d.h, GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("writeDem: cannot write " + file.string());
  return file;
}

void cutSea(EditableDem& d, float level) {
  for (float& v : d.z)
    if (v != kEditNodata && v <= level) v = kEditNodata;
}

void raiseShore(EditableDem& d, int cells, float level, unsigned seed) {
  std::vector<float> add(d.z.size(), 0.0f);
  std::uint64_t s = seed * 0x9E3779B97F4A7C15ull + 1;
  for (int r = 0; r < d.h; ++r)
    for (int c = 0; c < d.w; ++c) {
      const float v = d.at(c, r);
      if (v == kEditNodata || v <= level) continue;
      bool nearSea = false;
      for (int rr = r - cells; rr <= r + cells && !nearSea; ++rr)
        for (int cc = c - cells; cc <= c + cells && !nearSea; ++cc)
          nearSea = d.inside(cc, rr) && d.at(cc, rr) != kEditNodata && d.at(cc, rr) <= level;
      s ^= s << 13, s ^= s >> 7, s ^= s << 17; // xorshift: any fixed sequence will do
      if (nearSea)
        add[std::size_t(r) * std::size_t(d.w) + std::size_t(c)] = 5.0f + float(s % 1001) / 100.0f;
    }
  for (std::size_t i = 0; i < d.z.size(); ++i)
    d.z[i] += add[i];
}

void punch(EditableDem& d, int c0, int r0, int n) {
  for (int r = r0; r < r0 + n; ++r)
    for (int c = c0; c < c0 + n; ++c)
      if (d.inside(c, r)) d.at(c, r) = kEditNodata;
}

} // namespace macchia::test

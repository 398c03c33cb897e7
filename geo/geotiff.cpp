#include "geo/geotiff.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/gdal_util.hpp"
#include "geo/raster_source.hpp"

#include <algorithm>
#include <cmath>
#include <gdal_priv.h>

namespace macchia::geo {

namespace {

template <class T>
void writeBands(const std::string& path, const std::vector<const Grid<T>*>& bands,
                const LocalFrame& frame, const GeoTiffOptions& o, GDALDataType type,
                const char* predictor) {
  initGdal();
  if (bands.empty()) throw std::logic_error("writeGeoTiff: no bands");
  // GeoTIFF has no tag for category names: GDAL keeps them in a PAM side file
  // (PATH.aux.xml), which gdalinfo and QGIS read. PAM is off for everything
  // else (no stray side files), so it is switched on for this file only.
  struct PamForThisFile {
    bool on;
    explicit PamForThisFile(bool o)
        : on(o) {
      if (on) CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "YES");
    }
    ~PamForThisFile() {
      if (on) CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
    }
  } pam(!o.categoryNames.empty());
  const GridSpec& s = bands[0]->spec();
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  opts = CSLSetNameValue(opts, "PREDICTOR", predictor);
  // Strips compressed on every core; GDAL writes them in order, so the bytes
  // are those of one thread (GDAL >= 3.0).
  opts = CSLSetNameValue(opts, "NUM_THREADS", "ALL_CPUS");
  if (bands.size() >= 3 && type == GDT_Byte && o.colourTable.empty())
    opts = CSLSetNameValue(opts, "PHOTOMETRIC", "RGB");
  if (o.alpha && bands.size() == 4) opts = CSLSetNameValue(opts, "ALPHA", "YES");
  CPLErrorReset();
  // GDAL writes into memory; the file is written by writeWholeFile, whose every
  // write is checked (GDAL's own file writes do not all report a full disk).
  const std::string mem = vsimemName(".tif");
  detail::DatasetPtr ds(GDALCreate(GDALGetDriverByName("GTiff"), mem.c_str(), s.width, s.height,
                                   int(bands.size()), type, opts));
  CSLDestroy(opts);
  if (!ds) throw InputError("output: cannot create " + path + " (" + detail::lastGdalError() + ")");
  double gt[6] = {s.xMinM + frame.crsOffsetX(), s.cellM, 0.0,
                  s.yMaxM + frame.crsOffsetY(), 0.0,     -s.cellM};
  GDALSetGeoTransform(ds.get(), gt);
  GDALSetProjection(ds.get(), frame.crsWkt().c_str());
  if (!o.description.empty())
    GDALSetMetadataItem(ds.get(), "TIFFTAG_IMAGEDESCRIPTION", o.description.c_str(), nullptr);
  for (std::size_t b = 0; b < bands.size(); ++b) {
    if (!(bands[b]->spec() == s)) throw std::logic_error("writeGeoTiff: bands differ in geometry");
    GDALRasterBandH band = GDALGetRasterBand(ds.get(), int(b + 1));
    if (o.nodata) GDALSetRasterNoDataValue(band, *o.nodata);
    if (!o.colourTable.empty() && b == 0) {
      GDALColorTableH ct = GDALCreateColorTable(GPI_RGB);
      for (std::size_t i = 0; i < o.colourTable.size(); ++i) {
        GDALColorEntry e{o.colourTable[i][0], o.colourTable[i][1], o.colourTable[i][2],
                         o.colourTable[i][3]};
        GDALSetColorEntry(ct, int(i), &e);
      }
      GDALSetRasterColorTable(band, ct);
      GDALDestroyColorTable(ct);
      if (!o.categoryNames.empty()) {
        char** names = nullptr;
        for (const auto& n : o.categoryNames)
          names = CSLAddString(names, n.c_str());
        GDALSetRasterCategoryNames(band, names);
        CSLDestroy(names);
      }
    }
    // A single band goes in bands of rows, each flushed (compressed) before
    // the next: GDAL's block cache would otherwise hold the whole raster
    // until the file closes (93 MB for a 23 M-cell float grid). The strips
    // still reach the file in order: the same bytes.
    const int chunk = bands.size() == 1 ? 256 : s.height;
    for (int r0 = 0; r0 < s.height; r0 += chunk) {
      const int rows = std::min(chunk, s.height - r0);
      if (GDALRasterIO(band, GF_Write, 0, r0, s.width, rows, const_cast<T*>(bands[b]->row(r0)),
                       s.width, rows, type, 0, 0) != CE_None ||
          (rows < s.height && GDALFlushRasterCache(band) != CE_None))
        throw InputError("output: write error in " + path + " (" + detail::lastGdalError() + ")");
    }
  }
  ds.reset(); // flush and close; errors surface here
  if (CPLGetLastErrorType() >= CE_Failure) {
    VSIUnlink(mem.c_str());
    VSIUnlink((mem + ".aux.xml").c_str());
    throw OutputError("output: cannot finish " + path + " (" + detail::lastGdalError() + ")");
  }
  writeGdalMemFile(mem, path);
}

} // namespace

void writeGeoTiff(const std::string& path, const std::vector<const Grid<float>*>& bands,
                  const LocalFrame& frame, const GeoTiffOptions& o) {
  writeBands(path, bands, frame, o, GDT_Float32, "3");
}

void writeGeoTiff(const std::string& path, const std::vector<const Grid<std::uint16_t>*>& bands,
                  const LocalFrame& frame, const GeoTiffOptions& o) {
  writeBands(path, bands, frame, o, GDT_UInt16, "2");
}

void writeGeoTiff(const std::string& path, const std::vector<const Grid<std::uint8_t>*>& bands,
                  const LocalFrame& frame, const GeoTiffOptions& o) {
  writeBands(path, bands, frame, o, GDT_Byte, "2");
}

Grid<float> readLocalGeoTiff(const std::string& path, const LocalFrame& frame, int band) {
  initGdal();
  detail::DatasetPtr ds(GDALOpen(path.c_str(), GA_ReadOnly));
  if (!ds) throw InputError("cannot open " + path + " (" + detail::lastGdalError() + ")");
  double gt[6];
  if (GDALGetGeoTransform(ds.get(), gt) != CE_None || gt[2] != 0 || gt[4] != 0 ||
      std::abs(gt[1] + gt[5]) > 1e-9)
    throw InputError(path + ": not a north-up square-cell grid of the local frame");
  GridSpec s{GDALGetRasterXSize(ds.get()), GDALGetRasterYSize(ds.get()), gt[0] - frame.crsOffsetX(),
             gt[3] - frame.crsOffsetY(), gt[1]};
  Grid<float> g(s);
  if (band > GDALGetRasterCount(ds.get()) ||
      GDALRasterIO(GDALGetRasterBand(ds.get(), band), GF_Read, 0, 0, s.width, s.height,
                   g.values().data(), s.width, s.height, GDT_Float32, 0, 0) != CE_None)
    throw InputError(path + ": cannot read band " + std::to_string(band));
  return g;
}

} // namespace macchia::geo

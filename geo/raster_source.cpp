#include "geo/raster_source.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/gdal_util.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cstring>
#include <filesystem>
#include <gdal.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <limits>
#include <mutex>
#include <ogr_spatialref.h>

namespace macchia::geo {

using detail::DatasetPtr;

namespace detail {
std::string lastGdalError() {
  const char* msg = CPLGetLastErrorMsg();
  return (msg && *msg) ? std::string(msg) : std::string("no details from GDAL");
}
void check(CPLErr err, const std::string& what) {
  if (err != CE_None) throw InputError(what + " (" + lastGdalError() + ")");
}
OGRSpatialReference wgs84LonLat() {
  OGRSpatialReference s;
  s.SetWellKnownGeogCS("WGS84");
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}
} // namespace detail

void initGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No .aux.xml side files beside inputs or outputs: outputs must be exactly
    // what we write, and inputs are never touched.
    CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
    CPLSetConfigOption("GDAL_NUM_THREADS", "1");
    // GDAL's block cache defaults to 5 % of the machine's memory and fills
    // with the blocks of every raster written: on an island that is a gigabyte
    // held through the write. Rasters are read and written in whole rows, so
    // a small cache costs nothing. GDAL_CACHEMAX still overrides.
    if (!CPLGetConfigOption("GDAL_CACHEMAX", nullptr)) GDALSetCacheMax64(std::int64_t(128) << 20);
    CPLSetErrorHandler(CPLQuietErrorHandler);
    GDALAllRegister();
  });
}

struct RasterSource::Impl {
  std::vector<std::string> paths;
  std::string what;
  // Files and views that `ds` reads through. A view reads its file, a mosaic its
  // tiles: close in reverse order of opening.
  std::vector<DatasetPtr> parts;
  DatasetPtr ds;
  ~Impl() {
    ds.reset();
    while (!parts.empty())
      parts.pop_back();
  }
  OGRSpatialReference srs;
  std::array<double, 6> gt{};
  std::array<double, 6> invGt{};
  std::unique_ptr<OGRCoordinateTransformation> toLonLat;
  std::unique_ptr<OGRCoordinateTransformation> fromLonLat;

  GDALDatasetH h() const { return ds.get(); }

  void finish() {
    GDALGetGeoTransform(h(), gt.data());
    // A pixel of (nearly) zero width inverts to pixels of 1e300 (found by fuzz_raster).
    const double det = gt[1] * gt[5] - gt[2] * gt[4];
    bool finite = std::isfinite(det) && std::sqrt(std::abs(det)) >= 1e-12;
    if (finite && GDALInvGeoTransform(gt.data(), invGt.data()))
      for (double v : invGt)
        finite = finite && std::isfinite(v);
    else
      finite = false;
    if (!finite)
      throw InputError(what + ": " + paths[0] + " has a degenerate geotransform (pixel size " +
                       std::to_string(gt[1]) + " x " + std::to_string(gt[5]) + ")");
    srs = *GDALDataset::FromHandle(h())->GetSpatialRef();
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    OGRSpatialReference ll = detail::wgs84LonLat();
    toLonLat.reset(OGRCreateCoordinateTransformation(&srs, &ll));
    fromLonLat.reset(OGRCreateCoordinateTransformation(&ll, &srs));
    if (!toLonLat || !fromLonLat)
      throw InputError(what + ": " + paths[0] + ": its CRS cannot be transformed to WGS 84 (" +
                       detail::lastGdalError() + ")");
  }
};

namespace {

// The raster drivers a stranger's file may reach (docs/scene.md): GDAL has
// ~200, most of which we never mean to read and whose parsers we need not
// expose. GDAL tries only these.
const char* const kRasterDrivers[] = {"GTiff", "COG",         "VRT",    "SRTMHGT", "AAIGrid",
                                      "PNG",   "JPEG",        "HFA",    "EHdr",    "ENVI",
                                      "XYZ",   "JP2OpenJPEG", "netCDF", "GPKG",    nullptr};

DatasetPtr openAllowed(const std::string& path) {
  return DatasetPtr(GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kRasterDrivers,
                               nullptr, nullptr));
}

// An opened file and, where the scene supplies georeferencing or nodata, a
// virtual view of it that carries them. The view reads through the file's
// dataset, so both live together.
struct Opened {
  DatasetPtr file;
  DatasetPtr view;
  GDALDatasetH handle() const { return view ? view.get() : file.get(); }
};

Opened openChecked(const std::string& path, const SourceOptions& o) {
  initGdal();
  requireRegularFile(path, o.what.c_str()); // a FIFO would hang GDAL's open
  CPLErrorReset();
  DatasetPtr ds = openAllowed(path);
  if (!ds)
    throw InputError(o.what + ": GDAL cannot open " + path +
                     " as a raster of a format Macchia "
                     "reads (GeoTIFF, VRT, SRTM .hgt, ASCII grid, PNG/JPEG + world file, Erdas "
                     "IMG, EHdr/ENVI, XYZ, JPEG 2000, netCDF, GeoPackage) (" +
                     detail::lastGdalError() + ")");
  if (GDALGetRasterCount(ds.get()) < 1)
    throw InputError(o.what + ": " + path + " has no raster bands");

  double gt[6];
  const bool hasGt = GDALGetGeoTransform(ds.get(), gt) == CE_None;
  const bool hasCrs = GDALGetSpatialRef(ds.get()) != nullptr;
  if (o.crs && hasCrs && !o.boundsLonLat)
    throw InputError(o.what + ".crs: " + path + " has a CRS of its own (" +
                     std::string(OSRGetName(GDALGetSpatialRef(ds.get())) ?: "unnamed") +
                     "); crs is for a file with none; assign_crs = \"" + *o.crs +
                     "\" replaces the file's");
  const bool needsCopy = o.boundsLonLat || o.crs || o.assignCrs || o.nodata;
  if (!needsCopy) {
    if (!hasGt)
      throw InputError(o.what + ": " + path +
                       " has no georeferencing (no geotransform or world file); give its corners "
                       "as bounds_lonlat = [west, south, east, north]");
    if (!hasCrs)
      throw InputError(o.what + ": " + path +
                       " has a geotransform but no CRS (a world file?); give it as crs = "
                       "\"EPSG:...\"");
    return {std::move(ds), nullptr};
  }

  // Georeferencing from the scene: a virtual copy carries it, the file is untouched.
  DatasetPtr vrt(
      GDALCreateCopy(GDALGetDriverByName("VRT"), "", ds.get(), FALSE, nullptr, nullptr, nullptr));
  if (!vrt)
    throw InputError(o.what + ": cannot wrap " + path + " (" + detail::lastGdalError() + ")");
  GDALDataset* v = GDALDataset::FromHandle(vrt.get());
  if (o.boundsLonLat) {
    const LonLatBox& b = *o.boundsLonLat;
    if (!b.valid())
      throw InputError(o.what + ".bounds_lonlat: expected west < east and south < north");
    double g[6] = {b.west, (b.east - b.west) / v->GetRasterXSize(),   0.0, b.north,
                   0.0,    -(b.north - b.south) / v->GetRasterYSize()};
    v->SetGeoTransform(g);
    OGRSpatialReference ll = detail::wgs84LonLat();
    v->SetSpatialRef(&ll);
  } else if (!hasGt) {
    throw InputError(o.what + ": " + path +
                     " has no georeferencing (no geotransform or world file); give its corners as "
                     "bounds_lonlat = [west, south, east, north]");
  }
  if (o.crs) {
    OGRSpatialReference s;
    if (s.SetFromUserInput(o.crs->c_str()) != OGRERR_NONE)
      throw InputError(o.what + ".crs: GDAL does not know the CRS \"" + *o.crs + "\"");
    v->SetSpatialRef(&s);
  } else if (o.assignCrs) {
    OGRSpatialReference s;
    if (s.SetFromUserInput(o.assignCrs->c_str()) != OGRERR_NONE)
      throw InputError(o.what + ".assign_crs: GDAL does not know the CRS \"" + *o.assignCrs + "\"");
    v->SetSpatialRef(&s);
  } else if (!hasCrs && !o.boundsLonLat) {
    throw InputError(o.what + ": " + path +
                     " has a geotransform but no CRS (a world file?); give it as crs = "
                     "\"EPSG:...\"");
  }
  if (o.nodata)
    for (int b = 1; b <= v->GetRasterCount(); ++b)
      v->GetRasterBand(b)->SetNoDataValue(*o.nodata);
  return {std::move(ds), std::move(vrt)};
}

} // namespace

std::vector<std::string> rasterSideFiles(const std::string& path) {
  initGdal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return {};
  CPLErrorReset();
  DatasetPtr ds = openAllowed(path);
  if (!ds) return {};
  std::vector<std::string> out;
  char** list = GDALGetFileList(ds.get());
  const auto self = std::filesystem::weakly_canonical(path, ec);
  for (char** f = list; f && *f; ++f)
    if (std::filesystem::weakly_canonical(*f, ec) != self) out.emplace_back(*f);
  CSLDestroy(list);
  std::sort(out.begin(), out.end());
  return out;
}

RasterSource::RasterSource(std::unique_ptr<Impl> impl)
    : impl_(std::move(impl)) {}
RasterSource::RasterSource(RasterSource&&) noexcept = default;
RasterSource& RasterSource::operator=(RasterSource&&) noexcept = default;
RasterSource::~RasterSource() = default;

RasterSource RasterSource::open(const std::string& path, const SourceOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->paths = {path};
  impl->what = options.what;
  Opened o = openChecked(path, options);
  if (o.view) {
    impl->parts.push_back(std::move(o.file));
    impl->ds = std::move(o.view);
  } else {
    impl->ds = std::move(o.file);
  }
  impl->finish();
  return RasterSource(std::move(impl));
}

RasterSource RasterSource::mosaic(const std::vector<std::string>& paths,
                                  const SourceOptions& options) {
  if (paths.empty()) throw InputError(options.what + ": no raster paths given");
  if (paths.size() == 1) return open(paths[0], options);
  auto impl = std::make_unique<Impl>();
  impl->paths = paths;
  impl->what = options.what;
  std::vector<GDALDatasetH> handles;
  const OGRSpatialReference* first = nullptr;
  int bands = 0;
  for (const std::string& p : paths) {
    Opened o = openChecked(p, options);
    GDALDatasetH h = o.handle();
    impl->parts.push_back(std::move(o.file));
    if (o.view) impl->parts.push_back(std::move(o.view));
    const OGRSpatialReference* s = GDALDataset::FromHandle(h)->GetSpatialRef();
    if (!first) {
      first = s;
      bands = GDALGetRasterCount(h);
    } else {
      if (!s->IsSame(first))
        throw InputError(options.what + ": tiles must share one CRS, but " + p + " differs from " +
                         paths[0]);
      if (GDALGetRasterCount(h) != bands)
        throw InputError(options.what + ": tiles must have the same band count, but " + p +
                         " has " + std::to_string(GDALGetRasterCount(h)));
    }
    handles.push_back(h);
  }
  CPLErrorReset();
  int usageError = FALSE;
  GDALBuildVRTOptions* vo = GDALBuildVRTOptionsNew(nullptr, nullptr);
  impl->ds.reset(GDALBuildVRT("", int(handles.size()), handles.data(), nullptr, vo, &usageError));
  GDALBuildVRTOptionsFree(vo);
  if (!impl->ds)
    throw InputError(options.what + ": GDAL could not mosaic the tiles (" +
                     detail::lastGdalError() + ")");
  impl->finish();
  return RasterSource(std::move(impl));
}

const std::vector<std::string>& RasterSource::paths() const {
  return impl_->paths;
}
std::string RasterSource::driver() const {
  if (impl_->paths.size() > 1)
    return "VRT mosaic of " + std::to_string(impl_->paths.size()) + " tiles";
  GDALDriverH d = GDALGetDatasetDriver(impl_->h());
  return d ? GDALGetDriverShortName(d) : "unknown";
}
int RasterSource::width() const {
  return GDALGetRasterXSize(impl_->h());
}
int RasterSource::height() const {
  return GDALGetRasterYSize(impl_->h());
}
int RasterSource::bandCount() const {
  return GDALGetRasterCount(impl_->h());
}
std::string RasterSource::dataType(int band) const {
  return GDALGetDataTypeName(GDALGetRasterDataType(GDALGetRasterBand(impl_->h(), band)));
}
std::string RasterSource::datumName() const {
  const char* d = impl_->srs.GetAttrValue("DATUM");
  return d ? d : "";
}

bool RasterSource::crsLacksDatum() const {
  std::string d = datumName();
  for (char& c : d)
    c = char(std::tolower(std::uint8_t(c)));
  return d.empty() || d.find("unknown") != std::string::npos ||
         d.find("not specified") != std::string::npos ||
         d.find("not_specified") != std::string::npos || d.find("unnamed") != std::string::npos ||
         d.find("based on") != std::string::npos || d.find("based_on") != std::string::npos;
}

std::string RasterSource::bandDescription(int band) const {
  const char* d = GDALGetDescription(GDALGetRasterBand(impl_->h(), band));
  return d ? d : "";
}
bool RasterSource::isByte(int band) const {
  return GDALGetRasterDataType(GDALGetRasterBand(impl_->h(), band)) == GDT_Byte;
}
std::string RasterSource::crsName() const {
  const char* n = impl_->srs.GetName();
  return n ? n : "unnamed CRS";
}
std::optional<int> RasterSource::epsg() const {
  OGRSpatialReference s = impl_->srs;
  if (s.GetAuthorityCode(nullptr) == nullptr) s.AutoIdentifyEPSG();
  const char* auth = s.GetAuthorityName(nullptr);
  const char* code = s.GetAuthorityCode(nullptr);
  if (auth && code && std::string(auth) == "EPSG") return std::atoi(code);
  return std::nullopt;
}
std::string RasterSource::crsWkt() const {
  char* wkt = nullptr;
  impl_->srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}
bool RasterSource::crsIsGeographic() const {
  return impl_->srs.IsGeographic();
}
std::array<double, 6> RasterSource::geoTransform() const {
  return impl_->gt;
}
void* RasterSource::gdalHandle() const {
  return impl_->h();
}

std::array<double, 2> RasterSource::fromLonLat(double lon, double lat) const {
  double x = lon, y = lat;
  impl_->fromLonLat->Transform(1, &x, &y);
  return {x, y};
}
std::array<double, 2> RasterSource::toLonLat(double x, double y) const {
  impl_->toLonLat->Transform(1, &x, &y);
  return {x, y};
}

LonLatBox RasterSource::boundsLonLat() const {
  const auto& g = impl_->gt;
  const double w = width(), hgt = height();
  double xs[4] = {g[0], g[0] + w * g[1], g[0] + hgt * g[2], g[0] + w * g[1] + hgt * g[2]};
  double ys[4] = {g[3], g[3] + w * g[4], g[3] + hgt * g[5], g[3] + w * g[4] + hgt * g[5]};
  const double xmin = *std::min_element(xs, xs + 4), xmax = *std::max_element(xs, xs + 4);
  const double ymin = *std::min_element(ys, ys + 4), ymax = *std::max_element(ys, ys + 4);
  LonLatBox b;
  if (!impl_->toLonLat->TransformBounds(xmin, ymin, xmax, ymax, &b.west, &b.south, &b.east,
                                        &b.north, 21))
    throw InputError(impl_->what + ": cannot compute the lon/lat bounds of " + impl_->paths[0]);
  return b;
}

std::array<double, 2> RasterSource::pixelSizeMeters() const {
  const auto& g = impl_->gt;
  const double cx = width() / 2.0, cy = height() / 2.0;
  auto at = [&](double c, double r) {
    return toLonLat(g[0] + c * g[1] + r * g[2], g[3] + c * g[4] + r * g[5]);
  };
  const auto p = at(cx, cy), px = at(cx + 1, cy), py = at(cx, cy + 1);
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  double dx = 0, dy = 0;
  geod.Inverse(p[1], p[0], px[1], px[0], dx);
  geod.Inverse(p[1], p[0], py[1], py[0], dy);
  return {dx, dy};
}

std::optional<double> RasterSource::nodata(int band) const {
  int has = FALSE;
  const double v = GDALGetRasterNoDataValue(GDALGetRasterBand(impl_->h(), band), &has);
  if (has) return v;
  return std::nullopt;
}

BandStats RasterSource::stats(int band) const {
  GDALRasterBandH b = GDALGetRasterBand(impl_->h(), band);
  BandStats s;
  s.nodataValue = nodata(band);
  s.min = std::numeric_limits<double>::infinity();
  s.max = -std::numeric_limits<double>::infinity();
  const int w = width(), hgt = height();
  const double pixels = double(w) * double(hgt);
  s.approximate = pixels > double(1 << 26);
  // A sample reads rows of at most 4096 pixels picked evenly (nearest: real values).
  const int sw = s.approximate ? std::min(w, 4096) : w;
  const int sh = s.approximate ? std::min(hgt, 4096) : hgt;
  GDALRasterIOExtraArg extra;
  INIT_RASTERIO_EXTRA_ARG(extra);
  extra.eResampleAlg = GRIORA_NearestNeighbour;
  std::vector<double> row(static_cast<std::size_t>(sw));
  for (int r = 0; r < sh; ++r) {
    const int r0 = int(std::floor(double(r) * hgt / sh));
    const int r1 = std::max(r0 + 1, int(std::floor(double(r + 1) * hgt / sh)));
    const CPLErr err =
        s.approximate ? GDALRasterIOEx(b, GF_Read, 0, r0, w, r1 - r0, row.data(), sw, 1,
                                       GDT_Float64, 0, 0, &extra)
                      : GDALRasterIO(b, GF_Read, 0, r, w, 1, row.data(), w, 1, GDT_Float64, 0, 0);
    if (err != CE_None)
      throw InputError(impl_->what + ": read error in " + impl_->paths[0] + " (" +
                       detail::lastGdalError() + ")");
    for (double v : row) {
      if (std::isnan(v) || (s.nodataValue && v == *s.nodataValue)) {
        ++s.nodata;
        continue;
      }
      ++s.valid;
      s.min = std::min(s.min, v);
      s.max = std::max(s.max, v);
    }
  }
  if (s.approximate) {
    const double scale = pixels / (double(sw) * double(sh));
    s.valid = std::size_t(std::llround(double(s.valid) * scale));
    s.nodata = std::size_t(std::llround(double(s.nodata) * scale));
  }
  if (s.valid == 0) s.min = s.max = std::numeric_limits<double>::quiet_NaN();
  return s;
}

bool RasterSource::hasDataIn(const LonLatBox& box, int band) const {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (!impl_->fromLonLat->TransformBounds(box.west, box.south, box.east, box.north, &x0, &y0, &x1,
                                          &y1, 21))
    return true; // cannot tell: let the warp decide
  double c[4], r[4];
  GDALApplyGeoTransform(impl_->invGt.data(), x0, y0, &c[0], &r[0]);
  GDALApplyGeoTransform(impl_->invGt.data(), x1, y1, &c[1], &r[1]);
  GDALApplyGeoTransform(impl_->invGt.data(), x0, y1, &c[2], &r[2]);
  GDALApplyGeoTransform(impl_->invGt.data(), x1, y0, &c[3], &r[3]);
  // Clamped as doubles: a wild geotransform puts the box ±1e30 pixels away,
  // past what an int holds (UBSan: float-cast-overflow, found by fuzz_raster).
  const double lo[2] = {*std::min_element(c, c + 4), *std::min_element(r, r + 4)};
  const double hi[2] = {*std::max_element(c, c + 4), *std::max_element(r, r + 4)};
  if (!(std::isfinite(lo[0]) && std::isfinite(lo[1]) && std::isfinite(hi[0]) &&
        std::isfinite(hi[1])))
    return true; // cannot tell: let the warp decide
  const int cmin = int(std::clamp(std::floor(lo[0]), 0.0, double(width())));
  const int rmin = int(std::clamp(std::floor(lo[1]), 0.0, double(height())));
  const int cmax = int(std::clamp(std::ceil(hi[0]), 0.0, double(width())));
  const int rmax = int(std::clamp(std::ceil(hi[1]), 0.0, double(height())));
  if (cmax <= cmin || rmax <= rmin) return false;
  // A sparse file answers without a block read: its absent blocks read as
  // the nodata value, else as 0 (a height). A decimated read would fill every
  // absent block (150,000² pixels in 1024² tiles: 90 GB of memset).
  const auto nd = nodata(band);
  const int status = GDALGetDataCoverageStatus(GDALGetRasterBand(impl_->h(), band), cmin, rmin,
                                               cmax - cmin, rmax - rmin, 0, nullptr);
  if (!(status & GDAL_DATA_COVERAGE_STATUS_UNIMPLEMENTED) &&
      (status & GDAL_DATA_COVERAGE_STATUS_EMPTY))
    return !nd || (status & GDAL_DATA_COVERAGE_STATUS_DATA);
  const int bw = std::min(cmax - cmin, 2048), bh = std::min(rmax - rmin, 2048);
  std::vector<float> buf(static_cast<std::size_t>(bw) * bh);
  if (GDALRasterIO(GDALGetRasterBand(impl_->h(), band), GF_Read, cmin, rmin, cmax - cmin,
                   rmax - rmin, buf.data(), bw, bh, GDT_Float32, 0, 0) != CE_None)
    return true;
  for (float v : buf)
    if (!std::isnan(v) && !(nd && double(v) == *nd)) return true;
  return false;
}

RasterSource RasterSource::decimatedWindow(int x0, int y0, int w, int h, int outW, int outH,
                                           const std::vector<int>& bands, bool nearest) const {
  const int n = int(bands.size());
  const bool byte = isByte(bands[0]);
  const GDALDataType type = byte ? GDT_Byte : GDT_Float32;
  const std::size_t bytes = std::size_t(outW) * std::size_t(outH) * std::size_t(n) * (byte ? 1 : 4);
  if (outW < 1 || outH < 1 || bytes > (std::size_t(1) << 34))
    throw InputError(impl_->what + ": a decimated copy of " + impl_->paths[0] + " would be " +
                     std::to_string(outW) + " x " + std::to_string(outH) + " pixels");
  DatasetPtr mem(GDALCreate(GDALGetDriverByName("MEM"), "", outW, outH, n, type, nullptr));
  if (!mem)
    throw InputError(impl_->what + ": cannot allocate a decimated copy of " + impl_->paths[0]);
  GDALRasterIOExtraArg extra;
  INIT_RASTERIO_EXTRA_ARG(extra);
  extra.eResampleAlg = nearest ? GRIORA_NearestNeighbour : GRIORA_Average;
  std::vector<std::uint8_t> buf(std::size_t(outW) * outH * (byte ? 1 : 4));
  const double sx = double(w) / outW, sy = double(h) / outH;
  for (int i = 0; i < n; ++i) {
    GDALRasterBand* src = GDALDataset::FromHandle(impl_->h())->GetRasterBand(bands[i]);
    CPLErrorReset();
    // A sparse file (most blocks absent, as a GeoTIFF written with SPARSE_OK
    // leaves them) is read piece by piece, skipping the pieces GDAL says hold
    // no data: they read as the nodata value (else 0) without a block touched.
    const int status = GDALGetDataCoverageStatus(src, x0, y0, w, h, 0, nullptr);
    if ((status & GDAL_DATA_COVERAGE_STATUS_EMPTY) &&
        !(status & GDAL_DATA_COVERAGE_STATUS_UNIMPLEMENTED)) {
      int bw = 0, bh = 0;
      src->GetBlockSize(&bw, &bh);
      // Output pieces whose source windows span about 4 x 4 blocks.
      const int tw = std::max(1, int(std::floor(4.0 * std::max(bw, 1) / sx)));
      const int th = std::max(1, int(std::floor(4.0 * std::max(bh, 1) / sy)));
      const auto nd = nodata(bands[i]);
      const double empty = nd ? *nd : 0.0;
      const std::size_t px = byte ? 1 : 4;
      std::vector<std::uint8_t> piece(std::size_t(tw) * std::size_t(th) * px);
      for (int oy = 0; oy < outH; oy += th)
        for (int ox = 0; ox < outW; ox += tw) {
          const int pw = std::min(tw, outW - ox), ph = std::min(th, outH - oy);
          const double fx = x0 + ox * sx, fy = y0 + oy * sy, fw = pw * sx, fh = ph * sy;
          const int ix = int(std::floor(fx)), iy = int(std::floor(fy));
          const int iw = std::min(x0 + w, int(std::ceil(fx + fw))) - ix,
                    ih = std::min(y0 + h, int(std::ceil(fy + fh))) - iy;
          const int here = GDALGetDataCoverageStatus(src, ix, iy, iw, ih, 0, nullptr);
          if (here == GDAL_DATA_COVERAGE_STATUS_EMPTY) {
            for (int r = 0; r < ph; ++r)
              for (int c = 0; c < pw; ++c) {
                std::uint8_t* p = buf.data() + (std::size_t(oy + r) * outW + ox + c) * px;
                if (byte)
                  *p = std::uint8_t(std::clamp(empty, 0.0, 255.0));
                else {
                  const float v = float(empty);
                  std::memcpy(p, &v, 4);
                }
              }
            continue;
          }
          GDALRasterIOExtraArg sub = extra;
          sub.bFloatingPointWindowValidity = TRUE;
          sub.dfXOff = fx, sub.dfYOff = fy, sub.dfXSize = fw, sub.dfYSize = fh;
          detail::check(
              src->RasterIO(GF_Read, ix, iy, iw, ih, piece.data(), pw, ph, type, 0, 0, &sub),
              impl_->what + ": read error in " + impl_->paths[0]);
          for (int r = 0; r < ph; ++r)
            std::memcpy(buf.data() + (std::size_t(oy + r) * outW + ox) * px,
                        piece.data() + std::size_t(r) * pw * px, std::size_t(pw) * px);
        }
    } else {
      detail::check(
          src->RasterIO(GF_Read, x0, y0, w, h, buf.data(), outW, outH, type, 0, 0, &extra),
          impl_->what + ": read error in " + impl_->paths[0]);
    }
    GDALRasterBandH dst = GDALGetRasterBand(mem.get(), i + 1);
    detail::check(GDALRasterIO(dst, GF_Write, 0, 0, outW, outH, buf.data(), outW, outH, type, 0, 0),
                  impl_->what + ": cannot stage a decimated copy");
    if (const auto nd = nodata(bands[i])) GDALSetRasterNoDataValue(dst, *nd);
  }
  const auto& g = impl_->gt;
  double gt[6] = {g[0] + x0 * g[1] + y0 * g[2], g[1] * sx, g[2] * sy,
                  g[3] + x0 * g[4] + y0 * g[5], g[4] * sx, g[5] * sy};
  GDALSetGeoTransform(mem.get(), gt);
  GDALDataset::FromHandle(mem.get())->SetSpatialRef(&impl_->srs);
  auto impl = std::make_unique<Impl>();
  impl->paths = impl_->paths;
  impl->what = impl_->what;
  impl->ds = std::move(mem);
  impl->finish();
  return RasterSource(std::move(impl));
}

std::pair<std::vector<float>, int> RasterSource::look(int band, int maxSide) const {
  const int w = width(), h = height();
  const double scale = std::min(1.0, double(maxSide) / std::max(w, h));
  const int outW = std::max(1, int(std::lround(w * scale)));
  const int outH = std::max(1, int(std::lround(h * scale)));
  std::vector<float> v(std::size_t(outW) * std::size_t(outH));
  GDALRasterIOExtraArg extra;
  INIT_RASTERIO_EXTRA_ARG(extra);
  extra.eResampleAlg = GRIORA_NearestNeighbour;
  GDALRasterBand* src = GDALDataset::FromHandle(impl_->h())->GetRasterBand(band);
  CPLErrorReset();
  detail::check(src->RasterIO(GF_Read, 0, 0, w, h, v.data(), outW, outH, GDT_Float32, 0, 0, &extra),
                impl_->what + ": read error in " + impl_->paths[0]);
  const auto nd = nodata(band);
  for (float& x : v)
    if (!std::isfinite(x) || (nd && double(x) == float(*nd)) || std::abs(x) > 1e15f)
      x = std::numeric_limits<float>::quiet_NaN();
  return {std::move(v), outW};
}

std::vector<std::pair<std::string, std::string>> RasterSource::metadata() const {
  std::vector<std::pair<std::string, std::string>> out;
  auto add = [&](char** md) {
    for (char** p = md; p && *p; ++p) {
      const std::string kv = *p;
      const auto eq = kv.find('=');
      if (eq != std::string::npos) out.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
  };
  GDALDatasetH ds = impl_->h();
  add(GDALGetMetadata(ds, nullptr));
  add(GDALGetMetadata(ds, "IMAGERY"));
  if (bandCount() > 0) add(GDALGetMetadata(GDALGetRasterBand(ds, 1), nullptr));
  return out;
}

std::optional<double> RasterSource::valueAt(double lon, double lat, int band) const {
  const auto xy = fromLonLat(lon, lat);
  double col = 0, row = 0;
  GDALApplyGeoTransform(impl_->invGt.data(), xy[0], xy[1], &col, &row);
  if (!(col >= 0 && row >= 0 && col < width() && row < height())) return std::nullopt;
  const int c = int(std::floor(col)), r = int(std::floor(row));
  double v = 0;
  if (GDALRasterIO(GDALGetRasterBand(impl_->h(), band), GF_Read, c, r, 1, 1, &v, 1, 1, GDT_Float64,
                   0, 0) != CE_None)
    return std::nullopt;
  return v;
}

} // namespace macchia::geo

#include "geo/warp.hpp"

#include "geo/error.hpp"
#include "geo/gdal_util.hpp"

#include <algorithm>
#include <cmath>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdalwarper.h>
#include <limits>
#include <memory>

namespace macchia::geo {

namespace {

struct TransformContext {
  const LocalFrame* frame = nullptr;
  GridSpec target;
  double srcGt[6];
  double srcInvGt[6];
  OGRCoordinateTransformation* fromLonLat = nullptr; // null: source is WGS 84 lon/lat
  OGRCoordinateTransformation* toLonLat = nullptr;
  // Geographic sources: longitudes are taken within 180° of the source's
  // centre, so a raster across the antimeridian (179.9°..180.1°) is read whole.
  bool unwrapLon = false;
  double centreLon = 0.0;
};

// GDALTransformerFunc: pixel/line of the target <-> pixel/line of the source.
int localFrameTransform(void* arg, int dstToSrc, int count, double* x, double* y, double* z,
                        int* success) {
  auto* ctx = static_cast<TransformContext*>(arg);
  const GridSpec& t = ctx->target;
  for (int i = 0; i < count; ++i) {
    if (z) z[i] = 0.0;
    if (dstToSrc) {
      const LonLat ll = ctx->frame->toLonLat(t.xMinM + x[i] * t.cellM, t.yMaxM - y[i] * t.cellM);
      double sx = ll.lon, sy = ll.lat;
      if (ctx->unwrapLon) sx += 360.0 * std::round((ctx->centreLon - sx) / 360.0);
      if (ctx->fromLonLat && !ctx->fromLonLat->Transform(1, &sx, &sy)) {
        success[i] = FALSE;
        continue;
      }
      GDALApplyGeoTransform(ctx->srcInvGt, sx, sy, &x[i], &y[i]);
    } else {
      double sx = 0, sy = 0;
      GDALApplyGeoTransform(ctx->srcGt, x[i], y[i], &sx, &sy);
      if (ctx->toLonLat && !ctx->toLonLat->Transform(1, &sx, &sy)) {
        success[i] = FALSE;
        continue;
      }
      const LocalXY p = ctx->frame->toLocal(sy, sx);
      x[i] = (p.x - t.xMinM) / t.cellM;
      y[i] = (t.yMaxM - p.y) / t.cellM;
    }
    success[i] = TRUE;
  }
  return TRUE;
}

int gdalProgress(double fraction, const char*, void* arg) {
  const auto* fn = static_cast<const ProgressFn*>(arg);
  if (fn && *fn) (*fn)(fraction);
  return TRUE;
}

GDALResampleAlg toGdal(Resampling r) {
  switch (r) {
  case Resampling::Nearest:
    return GRA_NearestNeighbour;
  case Resampling::Cubic:
    return GRA_Cubic;
  case Resampling::Mode:
    return GRA_Mode;
  case Resampling::Bilinear:
    break;
  }
  return GRA_Bilinear;
}

// The target-grid <-> source-pixel mapping of one warp, and what it owns.
class SourceMapping {
public:
  SourceMapping(const RasterSource& source, const LocalFrame& frame, const GridSpec& target,
                double maxErrorPx = 0.001) {
    ctx_.frame = &frame;
    ctx_.target = target;
    const auto gt = source.geoTransform();
    std::copy(gt.begin(), gt.end(), ctx_.srcGt);
    if (!GDALInvGeoTransform(ctx_.srcGt, ctx_.srcInvGt))
      throw InputError("warp: " + source.paths()[0] + " has a degenerate geotransform");
    auto* src = static_cast<GDALDatasetH>(source.gdalHandle());
    const OGRSpatialReference* srcSrs = GDALDataset::FromHandle(src)->GetSpatialRef();
    if (srcSrs->IsGeographic()) {
      ctx_.unwrapLon = true;
      ctx_.centreLon = gt[0] + 0.5 * source.width() * gt[1] + 0.5 * source.height() * gt[2];
    }
    OGRSpatialReference ll = detail::wgs84LonLat();
    OGRSpatialReference s = *srcSrs;
    s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (!s.IsSame(&ll)) {
      fromLL_.reset(OGRCreateCoordinateTransformation(&ll, &s));
      toLL_.reset(OGRCreateCoordinateTransformation(&s, &ll));
      ctx_.fromLonLat = fromLL_.get();
      ctx_.toLonLat = toLL_.get();
    }
    // GDAL's approximator interpolates the exact mapping along scanlines where it
    // is linear to within 1/1000 of a source pixel (under 10 cm for SRTM): the
    // geodesy is evaluated at a few points per row instead of every cell.
    approx_ = GDALCreateApproxTransformer(localFrameTransform, &ctx_, maxErrorPx);
  }
  ~SourceMapping() { GDALDestroyApproxTransformer(approx_); }
  SourceMapping(const SourceMapping&) = delete;
  SourceMapping& operator=(const SourceMapping&) = delete;
  void* transformer() const { return approx_; }

private:
  TransformContext ctx_;
  std::unique_ptr<OGRCoordinateTransformation> fromLL_, toLL_;
  void* approx_ = nullptr;
};

} // namespace

Grid<std::uint8_t> sourceFootprint(const RasterSource& source, const LocalFrame& frame,
                                   const GridSpec& target) {
  initGdal();
  // Inside or out needs no 1/1000 pixel: a tenth keeps the geodesy to a few
  // points per row.
  const SourceMapping map(source, frame, target, 0.1);
  Grid<std::uint8_t> inside(target, 0);
  const int w = target.width, sw = source.width(), sh = source.height();
  const auto n = static_cast<std::size_t>(w);
  std::vector<double> x(n), y(n), z(n);
  std::vector<int> ok(n);
  for (int r = 0; r < target.height; ++r) {
    for (int c = 0; c < w; ++c)
      x[c] = c + 0.5, y[c] = r + 0.5, z[c] = 0.0;
    GDALApproxTransform(map.transformer(), TRUE, w, x.data(), y.data(), z.data(), ok.data());
    for (int c = 0; c < w; ++c)
      inside(c, r) = ok[c] && x[c] >= 0 && x[c] < sw && y[c] >= 0 && y[c] < sh;
  }
  return inside;
}

// The source pixel window under the target grid (its border mapped through
// the warp's own transform), padded by `pad` pixels and clamped to the raster.
bool windowUnder(const RasterSource& source, const SourceMapping& map, const GridSpec& target,
                 int pad, int win[4]) {
  std::vector<double> x, y;
  const int k = 64;
  for (int i = 0; i <= k; ++i) {
    const double u = double(i) / k;
    for (const auto& [px, py] :
         {std::pair{u * target.width, 0.0}, std::pair{u * target.width, double(target.height)},
          std::pair{0.0, u * target.height}, std::pair{double(target.width), u * target.height}})
      x.push_back(px), y.push_back(py);
  }
  std::vector<double> z(x.size(), 0.0);
  std::vector<int> ok(x.size(), 0);
  GDALApproxTransform(map.transformer(), TRUE, int(x.size()), x.data(), y.data(), z.data(),
                      ok.data());
  double c0 = 1e300, r0 = 1e300, c1 = -1e300, r1 = -1e300;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!ok[i] || !std::isfinite(x[i]) || !std::isfinite(y[i])) return false; // cannot tell
    c0 = std::min(c0, x[i]), c1 = std::max(c1, x[i]), r0 = std::min(r0, y[i]),
    r1 = std::max(r1, y[i]);
  }
  win[0] = int(std::clamp(std::floor(c0) - pad, 0.0, double(source.width())));
  win[1] = int(std::clamp(std::floor(r0) - pad, 0.0, double(source.height())));
  win[2] = int(std::clamp(std::ceil(c1) + pad, 0.0, double(source.width()))) - win[0];
  win[3] = int(std::clamp(std::ceil(r1) + pad, 0.0, double(source.height()))) - win[1];
  return win[2] > 0 && win[3] > 0;
}

namespace {

std::vector<Grid<float>> warpAtSourceResolution(const RasterSource& source,
                                                const std::vector<int>& bands,
                                                const LocalFrame& frame, const GridSpec& target,
                                                Resampling resampling, const ProgressFn& progress);

} // namespace

std::vector<Grid<float>> warpToLocal(const RasterSource& source, const std::vector<int>& bands,
                                     const LocalFrame& frame, const GridSpec& target,
                                     Resampling resampling, const ProgressFn& progress) {
  initGdal();
  // A raster much finer than the grid is first read at twice the grid's
  // resolution (GDAL's overviews or a decimated read): the warp then costs
  // what the scene grid costs, not what the file does. Once only: a window a
  // pixel or two wide cannot be made coarser (it recursed without end).
  const auto px = source.pixelSizeMeters();
  const double factor = std::floor(target.cellM / std::min(px[0], px[1]) / 2.0);
  if (factor >= 2 && std::isfinite(factor) && resampling != Resampling::Mode) {
    int win[4];
    const SourceMapping map(source, frame, target);
    const int pad = int(std::min(4.0 * factor, 1e6));
    if (windowUnder(source, map, target, pad, win)) {
      const int outW = std::max(1, int(std::ceil(win[2] / factor)));
      const int outH = std::max(1, int(std::ceil(win[3] / factor)));
      const RasterSource coarse = source.decimatedWindow(win[0], win[1], win[2], win[3], outW, outH,
                                                         bands, resampling == Resampling::Nearest);
      std::vector<int> renumbered(bands.size());
      for (std::size_t i = 0; i < bands.size(); ++i)
        renumbered[i] = int(i) + 1;
      return warpAtSourceResolution(coarse, renumbered, frame, target, resampling, progress);
    }
  }
  return warpAtSourceResolution(source, bands, frame, target, resampling, progress);
}

namespace {

std::vector<Grid<float>> warpAtSourceResolution(const RasterSource& source,
                                                const std::vector<int>& bands,
                                                const LocalFrame& frame, const GridSpec& target,
                                                Resampling resampling, const ProgressFn& progress) {
  auto* src = static_cast<GDALDatasetH>(source.gdalHandle());
  const int n = int(bands.size());
  detail::DatasetPtr dst(GDALCreate(GDALGetDriverByName("MEM"), "", target.width, target.height, n,
                                    GDT_Float32, nullptr));
  if (!dst)
    throw InputError("warp: cannot allocate a " + std::to_string(target.width) + "x" +
                     std::to_string(target.height) + " grid");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int b = 1; b <= n; ++b)
    GDALSetRasterNoDataValue(GDALGetRasterBand(dst.get(), b), nan);
  const SourceMapping map(source, frame, target);

  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->hSrcDS = src;
  wo->hDstDS = dst.get();
  wo->nBandCount = n;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int) * n));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int) * n));
  wo->padfSrcNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double) * n));
  wo->padfDstNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double) * n));
  bool anyNodata = false;
  for (int i = 0; i < n; ++i) {
    wo->panSrcBands[i] = bands[i];
    wo->panDstBands[i] = i + 1;
    const auto nd = source.nodata(bands[i]);
    // Float sources without a declared nodata still mark holes with NaN.
    wo->padfSrcNoDataReal[i] = nd ? *nd : std::numeric_limits<double>::quiet_NaN();
    anyNodata = anyNodata || nd.has_value() || source.dataType(bands[i]).starts_with("Float");
    wo->padfDstNoDataReal[i] = nan;
  }
  if (!anyNodata) {
    CPLFree(wo->padfSrcNoDataReal);
    wo->padfSrcNoDataReal = nullptr;
  }
  wo->eResampleAlg = toGdal(resampling);
  wo->eWorkingDataType = GDT_Float32;
  wo->pfnTransformer = GDALApproxTransform;
  wo->pTransformerArg = map.transformer();
  wo->pfnProgress = gdalProgress;
  wo->pProgressArg = const_cast<ProgressFn*>(&progress);
  wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", "NO_DATA");
  // A pixel is a hole only where every band is nodata (image edge wedges).
  wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "UNIFIED_SRC_NODATA", "YES");

  GDALWarpOperation op;
  CPLErrorReset();
  CPLErr err = op.Initialize(wo);
  if (err == CE_None) err = op.ChunkAndWarpImage(0, 0, target.width, target.height);
  GDALDestroyWarpOptions(wo);
  if (err != CE_None)
    throw InputError("warp: GDAL failed to resample " + source.paths()[0] + " (" +
                     detail::lastGdalError() + ")");

  std::vector<Grid<float>> out;
  for (int b = 1; b <= n; ++b) {
    Grid<float> g(target);
    if (GDALRasterIO(GDALGetRasterBand(dst.get(), b), GF_Read, 0, 0, target.width, target.height,
                     g.values().data(), target.width, target.height, GDT_Float32, 0, 0) != CE_None)
      throw InputError("warp: cannot read back the resampled grid (" + detail::lastGdalError() +
                       ")");
    out.push_back(std::move(g));
  }
  return out;
}

} // namespace

void pushPullFill(Grid<float>& grid) {
  // Pull: each coarser level averages its valid children (NaN where none).
  struct Level {
    int w, h;
    std::vector<float> v;
  };
  std::vector<Level> levels{
      {grid.width(), grid.height(), {grid.values().begin(), grid.values().end()}}};
  auto hasHoles = [](const Level& l) {
    return std::any_of(l.v.begin(), l.v.end(), [](float x) { return std::isnan(x); });
  };
  while (hasHoles(levels.back()) && (levels.back().w > 1 || levels.back().h > 1)) {
    const Level& f = levels.back();
    Level c{(f.w + 1) / 2, (f.h + 1) / 2, {}};
    c.v.assign(std::size_t(c.w) * c.h, std::numeric_limits<float>::quiet_NaN());
    for (int r = 0; r < c.h; ++r)
      for (int q = 0; q < c.w; ++q) {
        double sum = 0;
        int n = 0;
        for (int dr = 0; dr < 2; ++dr)
          for (int dq = 0; dq < 2; ++dq) {
            const int fr = 2 * r + dr, fq = 2 * q + dq;
            if (fr >= f.h || fq >= f.w) continue;
            const float x = f.v[std::size_t(fr) * f.w + fq];
            if (!std::isnan(x)) sum += x, ++n;
          }
        if (n) c.v[std::size_t(r) * c.w + q] = float(sum / n);
      }
    levels.push_back(std::move(c));
  }
  // Push: holes take the bilinear value of the (filled) level above them.
  for (std::size_t k = levels.size() - 1; k-- > 0;) {
    Level& f = levels[k];
    const Level& c = levels[k + 1];
    for (int r = 0; r < f.h; ++r)
      for (int q = 0; q < f.w; ++q) {
        float& x = f.v[std::size_t(r) * f.w + q];
        if (!std::isnan(x)) continue;
        const double cq = std::clamp((q + 0.5) / 2 - 0.5, 0.0, double(c.w - 1));
        const double cr = std::clamp((r + 0.5) / 2 - 0.5, 0.0, double(c.h - 1));
        const int q0 = int(cq), r0 = int(cr);
        const int q1 = std::min(q0 + 1, c.w - 1), r1 = std::min(r0 + 1, c.h - 1);
        const double u = cq - q0, t = cr - r0;
        auto at = [&](int qq, int rr) { return double(c.v[std::size_t(rr) * c.w + qq]); };
        x = float((1 - t) * ((1 - u) * at(q0, r0) + u * at(q1, r0)) +
                  t * ((1 - u) * at(q0, r1) + u * at(q1, r1)));
      }
  }
  std::copy(levels[0].v.begin(), levels[0].v.end(), grid.values().begin());
}

std::size_t fillHoles(Grid<float>& grid, const char* what) {
  initGdal();
  std::size_t holes = 0;
  for (float v : grid.values())
    holes += std::isnan(v) ? 1 : 0;
  if (holes == 0) return 0;
  if (holes == grid.values().size())
    throw InputError(std::string(what) + ": no valid value inside the scene extent (all nodata)");
  // GDAL's fill costs about holes x 32² samples (a 26 x 6323 grid of holes ran
  // past fuzz_raster's 20 s): past 50,000 hole cells the pyramid alone fills.
  if (holes > 50000) {
    pushPullFill(grid);
    return holes;
  }
  const GridSpec& s = grid.spec();
  detail::DatasetPtr ds(
      GDALCreate(GDALGetDriverByName("MEM"), "", s.width, s.height, 1, GDT_Float32, nullptr));
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  GDALSetRasterNoDataValue(band, std::numeric_limits<double>::quiet_NaN());
  detail::check(GDALRasterIO(band, GF_Write, 0, 0, s.width, s.height, grid.values().data(), s.width,
                             s.height, GDT_Float32, 0, 0),
                std::string(what) + ": cannot stage the grid for hole filling");
  // GDAL's inverse-distance fill reaches 32 cells: every void of a real DEM.
  // What it leaves (a DEM that is mostly nodata, a sea filled on request) is
  // filled by a push-pull pyramid, whose cost follows the grid.
  // Its work rasters stay in memory: by default GDAL writes them as GeoTIFFs
  // in the working directory, and a killed run would leave them there.
  char* fillOptions[] = {const_cast<char*>("TEMP_FILE_DRIVER=MEM"), nullptr};
  if (GDALFillNodata(band, nullptr, 32, 0, 0, fillOptions, nullptr, nullptr) != CE_None)
    throw InputError(std::string(what) + ": GDAL could not fill nodata holes (" +
                     detail::lastGdalError() + ")");
  detail::check(GDALRasterIO(band, GF_Read, 0, 0, s.width, s.height, grid.values().data(), s.width,
                             s.height, GDT_Float32, 0, 0),
                std::string(what) + ": cannot read the filled grid");
  bool left = false;
  for (float v : grid.values())
    left = left || std::isnan(v);
  if (left) pushPullFill(grid);
  return holes;
}

} // namespace macchia::geo

#include "geo/hillshade.hpp"

#include "geo/error.hpp"
#include "geo/gdal_util.hpp"
#include "geo/raster_source.hpp"

#include <gdal_priv.h>
#include <gdal_utils.h>

namespace macchia::geo {

Grid<std::uint8_t> hillshade(const Grid<float>& z) {
  initGdal();
  const GridSpec& s = z.spec();
  GDALDriverH mem = GDALGetDriverByName("MEM");
  detail::DatasetPtr src(GDALCreate(mem, "", s.width, s.height, 1, GDT_Float32, nullptr));
  double gt[6] = {s.xMinM, s.cellM, 0, s.yMaxM, 0, -s.cellM};
  GDALSetGeoTransform(src.get(), gt);
  detail::check(GDALRasterIO(GDALGetRasterBand(src.get(), 1), GF_Write, 0, 0, s.width, s.height,
                             const_cast<float*>(z.values().data()), s.width, s.height, GDT_Float32,
                             0, 0),
                "hillshade: cannot stage the DEM");
  const char* args[] = {"-of", "MEM", "-multidirectional", "-compute_edges", "-z", "1.5", nullptr};
  GDALDEMProcessingOptions* opts = GDALDEMProcessingOptionsNew(const_cast<char**>(args), nullptr);
  int usage = FALSE;
  detail::DatasetPtr shade(GDALDEMProcessing("", src.get(), "hillshade", nullptr, opts, &usage));
  GDALDEMProcessingOptionsFree(opts);
  if (!shade) throw InputError("hillshade: GDAL failed (" + detail::lastGdalError() + ")");
  Grid<std::uint8_t> out(s);
  detail::check(GDALRasterIO(GDALGetRasterBand(shade.get(), 1), GF_Read, 0, 0, s.width, s.height,
                             out.values().data(), s.width, s.height, GDT_Byte, 0, 0),
                "hillshade: cannot read the result");
  return out;
}

} // namespace macchia::geo

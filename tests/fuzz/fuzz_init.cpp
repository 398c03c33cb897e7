// `macchia init`'s inspection on GDAL's in-memory files: any bytes as the DEM,
// or as the DEM and its land-cover map, or as the DEM and its image, through
// the look at the values, the sea convention, the codes, the sensor and time
// guesses and the scene text (which must parse as a scene).
#include "fuzz_support.hpp"
#include "geo/raster_source.hpp"
#include "pipeline/init_scene.hpp"

#include <cpl_vsi.h>
#include <toml++/toml.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kNames[] = {"dem.tif", "dem.asc", "N32E034.hgt", "dem.png",
                                 "dem.vrt", "dem.img", "dem.bil",     "dem.xyz"};
  const std::string path = std::string("/vsimem/fuzz_init/") + kNames[data[0] % 8];
  VSILFILE* f = VSIFileFromMemBuffer(path.c_str(), const_cast<GByte*>(data + 1), size - 1, FALSE);
  VSIFCloseL(f);
  macchia::fuzz::expectCleanAnswer([&] {
    macchia::InitRequest rq;
    rq.dems = {path};
    const int role = (data[0] / 8) % 3;
    if (role == 1) rq.landcover = path;
    if (role == 2) rq.image = path;
    rq.name = "fuzz \"place\"\n";
    rq.dir = macchia::fuzz::scratch();
    const macchia::InitPlan plan = macchia::planInit(rq);
    // What init writes is TOML (a parse error here is a bug, not bad input).
    (void)toml::parse(std::string_view(plan.sceneText), std::string_view("fuzz scene.toml"));
  });
  VSIUnlink(path.c_str());
  return 0;
}

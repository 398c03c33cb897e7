// `macchia info RASTER`: a short gdalinfo in the terms Macchia uses.
#include "app/commands.hpp"
#include "geo/raster_source.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace macchia::app {

void addInfoCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("info", "Describe a raster: driver, CRS, size, resolution, "
                                         "lon/lat bounds, value range, nodata count");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("RASTER", *path, "Any raster GDAL reads (GeoTIFF, .hgt, .asc, PNG + world file)")
      ->required();
  cmd->add_flag("--json", *json, "Print one JSON object instead of text");
  cmd->callback([path, json, &exitCode] {
    geo::SourceOptions options;
    options.what = "info";
    const geo::RasterSource src = geo::RasterSource::open(*path, options);
    nlohmann::ordered_json j;
    j["file"] = *path;
    j["driver"] = src.driver();
    j["crs"] = src.crsName();
    if (auto e = src.epsg()) j["epsg"] = *e;
    j["width"] = src.width();
    j["height"] = src.height();
    const auto gt = src.geoTransform();
    j["pixel_size"] = {gt[1], gt[5]};
    const auto m = src.pixelSizeMeters();
    j["pixel_size_m"] = {m[0], m[1]};
    const auto b = src.boundsLonLat();
    j["bounds_lonlat"] = {b.west, b.south, b.east, b.north};
    j["bands"] = nlohmann::ordered_json::array();
    for (int i = 1; i <= src.bandCount(); ++i) {
      const geo::BandStats s = src.stats(i);
      nlohmann::ordered_json band = {{"band", i}, {"type", src.dataType(i)}};
      if (s.nodataValue) band["nodata_value"] = *s.nodataValue;
      if (s.valid) band["min"] = s.min, band["max"] = s.max;
      band["nodata_count"] = s.nodata;
      if (s.approximate) band["approximate"] = true;
      j["bands"].push_back(band);
    }
    if (*json) {
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s\n  driver      %s\n  crs         %s", path->c_str(), src.driver().c_str(),
                  src.crsName().c_str());
      if (auto e = src.epsg()) std::printf(" (EPSG:%d)", *e);
      std::printf("\n  size        %d x %d, %d band(s)\n", src.width(), src.height(),
                  src.bandCount());
      std::printf("  resolution  %.9g x %.9g (native units), about %.2f x %.2f m\n", gt[1], -gt[5],
                  m[0], m[1]);
      std::printf("  bounds      lon %.7f .. %.7f, lat %.7f .. %.7f\n", b.west, b.east, b.south,
                  b.north);
      for (const auto& band : j["bands"]) {
        std::printf("  band %d      %s", band["band"].get<int>(),
                    band["type"].get<std::string>().c_str());
        if (band.contains("min"))
          std::printf(", values %.6g .. %.6g", band["min"].get<double>(),
                      band["max"].get<double>());
        const bool approx = band.contains("approximate");
        std::printf(", %s%zu nodata pixel(s)", approx ? "about " : "",
                    band["nodata_count"].get<std::size_t>());
        if (band.contains("nodata_value"))
          std::printf(" (nodata = %g)", band["nodata_value"].get<double>());
        if (approx) std::printf(" (from a 4096 x 4096 sample)");
        std::printf("\n");
      }
    }
    exitCode = 0;
  });
}

} // namespace macchia::app

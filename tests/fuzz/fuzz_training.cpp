// Training labels: any bytes as a GeoJSON or GeoPackage (through the vector
// driver allow-list) -> labelled shapes on a small image grid, or a clear error.
#include "classify/training_samples.hpp"
#include "fuzz_support.hpp"
#include "geo/labelled_shapes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto p = macchia::fuzz::writeScratch(data[0] & 1 ? "labels.gpkg" : "labels.geojson",
                                             data + 1, size - 1);
  macchia::fuzz::expectCleanAnswer([&] {
    namespace classify = macchia::classify;
    namespace geo = macchia::geo;
    const auto shapes = geo::readLabelledShapes(p.string(), "class", 10'000);
    classify::ClassSet classes;
    for (const char* name : {"sea", "woodland", "built_up"})
      classes.classes.push_back({name, classify::Cover::Bare, {}, {}, false});
    // A 200 x 200 grid of 30 m cells with lon/lat 34.9..35.0 / 32.7..32.8 on it.
    const geo::Grid<std::uint8_t> valid(geo::GridSpec{200, 200, 0, 6000, 30}, 1);
    (void)classify::trainingSamples(
        shapes, classes,
        [](const geo::LonLat& q) {
          return geo::LocalXY{(q.lon - 34.9) * 60000, (q.lat - 32.7) * 60000};
        },
        valid, 1000.0, "labels");
  });
  return 0;
}

// The OpenStreetMap reader on any bytes, as an .osm (XML) or an .osm.pbf
// file (issue 37): an extract, or a clean InputError.
#include "fuzz_support.hpp"
#include "geo/osm_extract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const char* name = data[0] % 2 ? "fuzz.osm" : "fuzz.osm.pbf";
  const auto path = macchia::fuzz::writeScratch(name, data + 1, size - 1);
  macchia::fuzz::expectCleanAnswer([&] {
    (void)macchia::geo::readOsmExtract(path.string(), "fuzz osm.path", 100'000, 1'000'000);
  });
  return 0;
}

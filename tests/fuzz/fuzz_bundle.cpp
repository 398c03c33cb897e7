// The bundle reader: a copy of the sample bundle with one of its files replaced
// by the input (report.json, the grass and plant files, species.json, the
// terrain glTF, a splat map) -> a bundle, or a clear error.
#include "bundle/bundle.hpp"
#include "fuzz_support.hpp"

#include <filesystem>

namespace fs = std::filesystem;

namespace {
const fs::path& copy() {
  static const fs::path dir = [] {
    const fs::path d = macchia::fuzz::scratch() / "bundle";
    fs::remove_all(d);
    fs::copy(MACCHIA_FUZZ_BUNDLE, d, fs::copy_options::recursive);
    return d;
  }();
  return dir;
}
const char* kFiles[] = {"report.json",  "grass.bin",   "plants.bin",
                        "species.json", "terrain.glb", "splat_0.png"};
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const fs::path target = copy() / kFiles[data[0] % 6];
  const fs::path saved = macchia::fuzz::scratch() / "saved";
  fs::copy_file(target, saved, fs::copy_options::overwrite_existing);
  {
    std::ofstream f(target, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  macchia::fuzz::expectCleanAnswer([&] {
    const macchia::bundle::BundleReader r(copy());
    (void)r.terrainTiles();
    if (r.hasCover())
      for (int i = 0; i < r.regions().count(); i += 7) {
        (void)r.grass(i);
        (void)r.plants(i);
      }
  });
  fs::copy_file(saved, target, fs::copy_options::overwrite_existing);
  return 0;
}

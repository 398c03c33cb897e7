// The scene reader: TOML text -> a Scene (and its stage keys), or a clear error.
#include "fuzz_support.hpp"
#include "pipeline/stage_keys.hpp"
#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto p = macchia::fuzz::writeScratch("scene.toml", data, size);
  macchia::fuzz::expectCleanAnswer([&] {
    const macchia::Scene s = macchia::loadScene(p);
    (void)macchia::stageKeys(s); // hashes the named files: missing ones are fine
  });
  return 0;
}

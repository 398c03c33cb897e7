// Walk paths: any bytes as a TOML path or a GPX track over the sample bundle ->
// poses (bounded in number), or a clear error.
#include "bundle/bundle.hpp"
#include "bundle/walk_path.hpp"
#include "fuzz_support.hpp"

namespace {
const macchia::bundle::SceneBundle& sample() {
  static const macchia::bundle::SceneBundle b = macchia::bundle::loadBundle(MACCHIA_FUZZ_BUNDLE);
  return b;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto p =
      macchia::fuzz::writeScratch(data[0] & 1 ? "path.gpx" : "path.toml", data + 1, size - 1);
  macchia::fuzz::expectCleanAnswer([&] {
    const auto path = macchia::bundle::readWalkPath(p.string(), sample());
    (void)macchia::bundle::walkPoses(path, sample());
  });
  return 0;
}

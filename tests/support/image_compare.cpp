#include "support/image_compare.hpp"

#include "support/test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace macchia::test {

std::string compareToGolden(const io::Image8& a, const std::string& name,
                            const CompareLimits& lim) {
  namespace fs = std::filesystem;
  const fs::path golden = fs::path(MACCHIA_SOURCE_DIR) / "tests/golden" / (name + ".png");
  if (const char* u = std::getenv("MACCHIA_UPDATE_GOLDENS"); u && std::string(u) == "1") {
    io::writeImage(golden.string(), a);
    return "";
  }
  if (!fs::exists(golden))
    return "no golden " + golden.string() + " (run with MACCHIA_UPDATE_GOLDENS=1)";
  const io::Image8 g = io::readImage8(golden.string());
  if (g.width != a.width || g.height != a.height || g.channels != a.channels)
    return "size differs from the golden " + golden.string();
  int maxDiff = 0;
  double sum = 0;
  std::size_t failing = 0;
  io::Image8 diff{a.width, a.height, 3,
                  std::vector<std::uint8_t>(std::size_t(a.width) * a.height * 3)};
  for (std::size_t i = 0; i < std::size_t(a.width) * a.height; ++i) {
    int worst = 0;
    for (int c = 0; c < a.channels; ++c) {
      const int d = std::abs(int(a.pixels[i * std::size_t(a.channels) + std::size_t(c)]) -
                             int(g.pixels[i * std::size_t(a.channels) + std::size_t(c)]));
      worst = std::max(worst, d);
      sum += d;
    }
    maxDiff = std::max(maxDiff, worst);
    failing += worst > lim.pixelThreshold;
    for (int c = 0; c < 3; ++c)
      diff.pixels[i * 3 + std::size_t(c)] = std::uint8_t(std::min(255, worst * 4));
  }
  const double mean = sum / double(a.pixels.size());
  const double frac = double(failing) / double(std::size_t(a.width) * a.height);
  if (maxDiff <= lim.maxDiff && mean <= lim.meanDiff && frac <= lim.failingFraction) return "";
  const fs::path dir = freshDir("golden-" + name);
  io::writeImage((dir / (name + ".actual.png")).string(), a);
  io::writeImage((dir / (name + ".diff.png")).string(), diff);
  std::ostringstream s;
  s << name << ": max diff " << maxDiff << " (limit " << lim.maxDiff << "), mean " << mean
    << " (limit " << lim.meanDiff << "), failing pixels " << frac * 100 << " % (limit "
    << lim.failingFraction * 100 << " %); actual and diff in " << dir.string();
  return s.str();
}

} // namespace macchia::test

#include "classify/haze.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::classify {

HazeCorrection identityHaze() {
  HazeCorrection h;
  for (auto& t : h.table)
    for (int v = 0; v < 256; ++v)
      t[v] = std::uint8_t(v);
  return h;
}

HazeCorrection estimateHaze(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* mask,
                            const HazeSettings& s) {
  HazeCorrection h = identityHaze();
  if (!s.enabled) return h;
  std::array<std::array<std::size_t, 256>, 3> hist{};
  std::size_t n = 0;
  const auto px = rgb.values();
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (mask && !mask->values()[i]) continue;
    ++hist[0][px[i].r], ++hist[1][px[i].g], ++hist[2][px[i].b];
    ++n;
  }
  if (n == 0) return h;
  const double target = std::max(1.0, n * s.darkPercentile / 100.0);
  for (int c = 0; c < 3; ++c) {
    std::size_t acc = 0;
    int v = 0;
    for (; v < 255; ++v) {
      acc += hist[c][v];
      if (double(acc) >= target) break;
    }
    h.darkObject[c] = v;
  }
  // The strongest haze of the modelled spectrum that leaves every band's dark
  // object at or above 0: a blue dark object (water, haze) allows a lot, a
  // green or red one (vegetation, soil in shadow) only a little.
  std::array<double, 3> shape{};
  double scale = 1e9;
  for (int c = 0; c < 3; ++c) {
    shape[c] = std::pow(s.wavelengthsNm[0] / s.wavelengthsNm[c], s.scatteringExponent);
    scale = std::min(scale, h.darkObject[c] / shape[c]);
  }
  for (int c = 0; c < 3; ++c) {
    h.haze[c] = s.strength * scale * shape[c];
    for (int v = 0; v < 256; ++v)
      h.table[c][v] = std::uint8_t(std::clamp(std::lround(v - h.haze[c]), 0l, 255l));
  }
  return h;
}

geo::Grid<geo::Rgb8> applyHaze(const geo::Grid<geo::Rgb8>& rgb, const HazeCorrection& h) {
  geo::Grid<geo::Rgb8> out(rgb.spec());
  for (std::size_t i = 0; i < rgb.values().size(); ++i) {
    const geo::Rgb8 v = rgb.values()[i];
    out.values()[i] = {h.table[0][v.r], h.table[1][v.g], h.table[2][v.b]};
  }
  return out;
}

} // namespace macchia::classify

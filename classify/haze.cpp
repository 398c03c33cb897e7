#include "classify/haze.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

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
  // Per-channel histograms, summed over blocks in parallel (integer sums: the
  // same on any thread count). Four interleaved copies per block, so runs of
  // equal values do not serialise on one counter.
  using Hist = std::array<std::array<std::uint32_t, 256>, 12>; // 4 copies x 3 channels
  const auto px = rgb.values();
  const std::uint8_t* valid = mask ? mask->values().data() : nullptr;
  struct Sum {
    std::array<std::array<std::size_t, 256>, 3> hist{};
    std::size_t n = 0;
  };
  constexpr std::size_t kBlock = std::size_t(1) << 20; // < 2^32 per counter
  const Sum total = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, px.size(), kBlock), Sum{},
      [&](const tbb::blocked_range<std::size_t>& range, Sum acc) {
        for (std::size_t b0 = range.begin(); b0 < range.end(); b0 += kBlock) {
          const std::size_t b1 = std::min(range.end(), b0 + kBlock);
          Hist counts{};
          std::size_t i = b0, n = 0;
          if (!valid) {
            for (; i + 4 <= b1; i += 4)
              for (int k = 0; k < 4; ++k) {
                const geo::Rgb8 v = px[i + std::size_t(k)];
                ++counts[std::size_t(3 * k)][v.r], ++counts[std::size_t(3 * k + 1)][v.g],
                    ++counts[std::size_t(3 * k + 2)][v.b];
              }
            n += i - b0;
          }
          for (; i < b1; ++i) {
            if (valid && !valid[i]) continue;
            ++counts[0][px[i].r], ++counts[1][px[i].g], ++counts[2][px[i].b];
            ++n;
          }
          for (int c = 0; c < 3; ++c)
            for (int v = 0; v < 256; ++v)
              for (int k = 0; k < 4; ++k)
                acc.hist[std::size_t(c)][std::size_t(v)] +=
                    counts[std::size_t(3 * k + c)][std::size_t(v)];
          acc.n += n;
        }
        return acc;
      },
      [](Sum a, const Sum& b) {
        for (int c = 0; c < 3; ++c)
          for (int v = 0; v < 256; ++v)
            a.hist[std::size_t(c)][std::size_t(v)] += b.hist[std::size_t(c)][std::size_t(v)];
        a.n += b.n;
        return a;
      });
  const auto& hist = total.hist;
  const std::size_t n = total.n;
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

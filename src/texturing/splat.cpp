#include "texturing/splat.hpp"

#include "geo/colour_space.hpp"

#include <algorithm>
#include <cmath>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace macchia::texturing {

SplatMaps computeSplat(const weights::GridWeighting& weighting,
                       const std::vector<std::array<double, 3>>& meanSrgb, int fallback) {
  const geo::GridSpec& g = weighting.grid();
  const int n = int(weighting.objectCount());
  const int w = g.width;
  SplatMaps out;
  out.grid = g;
  out.textureCount = n;
  const int mapCount = (n + 3) / 4;
  out.maps.assign(std::size_t(mapCount), std::vector<std::uint8_t>(g.cells() * 4, 0));
  out.colourMap = geo::Grid<geo::Rgb8>(g);
  const geo::Srgb8Encoder toSrgb8;
  std::vector<std::array<double, 3>> lin(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c)
      lin[k][c] = geo::srgb8ToLinear(meanSrgb[k][c]);

  // Per-row partial sums, joined in row order: the thread count never changes a result.
  std::vector<std::vector<double>> rowCoverage(static_cast<std::size_t>(g.height),
                                               std::vector<double>(std::size_t(n), 0.0));
  std::vector<std::vector<std::uint8_t>> rowNonZero(static_cast<std::size_t>(g.height),
                                                    std::vector<std::uint8_t>(std::size_t(n), 0));
  std::vector<std::size_t> rowUncovered(static_cast<std::size_t>(g.height), 0);

  tbb::parallel_for(
      tbb::blocked_range<int>(0, g.height, 8), [&](const tbb::blocked_range<int>& rows) {
        // Row buffers, reused across the rows of this block.
        std::vector<std::vector<float>> wk(static_cast<std::size_t>(n),
                                           std::vector<float>(static_cast<std::size_t>(w)));
        std::vector<std::vector<std::uint8_t>> q(
            static_cast<std::size_t>(n), std::vector<std::uint8_t>(static_cast<std::size_t>(w)));
        std::vector<float*> ptrs;
        for (auto& v : wk)
          ptrs.push_back(v.data());
        std::vector<float> inv(static_cast<std::size_t>(w)), lr(static_cast<std::size_t>(w)),
            lg(lr), lb(lr);
        std::vector<int> total(static_cast<std::size_t>(w));
        for (int r = rows.begin(); r < rows.end(); ++r) {
          weighting.row(r, ptrs);
          // Column-wise passes over contiguous floats (they vectorise).
          std::fill(inv.begin(), inv.end(), 0.0f);
          for (int k = 0; k < n; ++k) {
            float* a = wk[k].data();
            bool any = false;
            for (int c = 0; c < w; ++c) {
              a[c] = std::max(a[c], 0.0f);
              inv[c] += a[c];
              any = any || a[c] > 0.0f;
            }
            if (any) rowNonZero[r][k] = 1;
          }
          for (int c = 0; c < w; ++c) {
            if (inv[c] <= 0.0f) { // nothing has weight: the fallback texture
              wk[std::size_t(fallback)][c] = 1.0f;
              inv[c] = 1.0f;
              ++rowUncovered[r];
            }
            inv[c] = 1.0f / inv[c];
          }
          std::fill(total.begin(), total.end(), 0);
          std::fill(lr.begin(), lr.end(), 0.0f);
          std::fill(lg.begin(), lg.end(), 0.0f);
          std::fill(lb.begin(), lb.end(), 0.0f);
          for (int k = 0; k < n; ++k) {
            float* a = wk[k].data();
            std::uint8_t* qk = q[k].data();
            const float cr = float(lin[k][0]), cg = float(lin[k][1]), cb = float(lin[k][2]);
            double cov = 0.0;
            for (int c = 0; c < w; ++c) {
              a[c] *= inv[c];
              const float scaled = a[c] * 255.0f;
              const int qi = int(scaled); // floor: scaled >= 0
              qk[c] = std::uint8_t(qi);
              total[c] += qi;
              lr[c] += a[c] * cr, lg[c] += a[c] * cg, lb[c] += a[c] * cb;
              cov += a[c];
            }
            rowCoverage[r][k] = cov;
          }
          // Largest remainder: give the missing units to the largest remainders,
          // so the bytes sum to exactly 255 (ties go to the first texture).
          const std::size_t row0 = std::size_t(r) * w;
          for (int c = 0; c < w; ++c) {
            int deficit = 255 - total[c];
            while (deficit-- > 0) {
              int best = -1;
              float bestRem = -1.0f;
              for (int k = 0; k < n; ++k) {
                const float rem = wk[k][c] * 255.0f - float(q[k][c]);
                if (rem > bestRem) bestRem = rem, best = k;
              }
              ++q[std::size_t(best)][c];
              wk[std::size_t(best)][c] = -1.0f; // once per texture (deficit < n)
            }
            for (int k = 0; k < n; ++k)
              out.maps[std::size_t(k / 4)][(row0 + c) * 4 + std::size_t(k % 4)] = q[k][c];
            out.colourMap(c, r) = {toSrgb8(lr[c]), toSrgb8(lg[c]), toSrgb8(lb[c])};
          }
        }
      });

  out.coverage.assign(std::size_t(n), 0.0);
  out.everywhereZero.assign(std::size_t(n), true);
  std::size_t uncovered = 0;
  for (int r = 0; r < g.height; ++r) {
    for (int k = 0; k < n; ++k) {
      out.coverage[k] += rowCoverage[r][k];
      if (rowNonZero[r][k]) out.everywhereZero[k] = false;
    }
    uncovered += rowUncovered[r];
  }
  for (double& c : out.coverage)
    c /= double(g.cells());
  out.uncoveredFraction = double(uncovered) / double(g.cells());
  return out;
}

} // namespace macchia::texturing

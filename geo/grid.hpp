#pragma once
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace macchia::geo {

// A north-up regular grid in the local metric frame (metres east/north of the
// frame origin). The one pixel convention of the project: cell (col, row) covers
// x in [xMinM + col*cellM, xMinM + (col+1)*cellM] and y in
// [yMaxM - (row+1)*cellM, yMaxM - row*cellM]; its value belongs to the cell centre.
// Row 0 is the northern edge.
struct GridSpec {
  int width = 0;
  int height = 0;
  double xMinM = 0.0;
  double yMaxM = 0.0;
  double cellM = 1.0;

  double xMaxM() const { return xMinM + width * cellM; }
  double yMinM() const { return yMaxM - height * cellM; }
  double widthM() const { return width * cellM; }
  double heightM() const { return height * cellM; }
  std::size_t cells() const { return std::size_t(width) * std::size_t(height); }
  double centreX(int col) const { return xMinM + (col + 0.5) * cellM; }
  double centreY(int row) const { return yMaxM - (row + 0.5) * cellM; }
  // Fractional column/row of a local point in cell-centre units (0 = first centre).
  double colOf(double xM) const { return (xM - xMinM) / cellM - 0.5; }
  double rowOf(double yM) const { return (yMaxM - yM) / cellM - 0.5; }
  bool contains(double xM, double yM) const {
    return xM >= xMinM && xM <= xMaxM() && yM >= yMinM() && yM <= yMaxM;
  }
  bool operator==(const GridSpec&) const = default;
};

template <class T> class Grid {
public:
  Grid() = default;
  explicit Grid(const GridSpec& spec, T fill = T{})
      : spec_(spec)
      , values_(spec.cells(), fill) {}

  const GridSpec& spec() const { return spec_; }
  int width() const { return spec_.width; }
  int height() const { return spec_.height; }
  bool empty() const { return values_.empty(); }

  T& operator()(int col, int row) {
    assert(col >= 0 && col < spec_.width && row >= 0 && row < spec_.height);
    return values_[std::size_t(row) * spec_.width + col];
  }
  const T& operator()(int col, int row) const {
    assert(col >= 0 && col < spec_.width && row >= 0 && row < spec_.height);
    return values_[std::size_t(row) * spec_.width + col];
  }
  // Clamped access: border cells extend outwards.
  const T& clamped(int col, int row) const {
    return (*this)(std::clamp(col, 0, spec_.width - 1), std::clamp(row, 0, spec_.height - 1));
  }
  std::span<T> values() { return values_; }
  std::span<const T> values() const { return values_; }
  T* row(int r) { return values_.data() + std::size_t(r) * spec_.width; }
  const T* row(int r) const { return values_.data() + std::size_t(r) * spec_.width; }

private:
  GridSpec spec_;
  std::vector<T> values_;
};

// Bilinear sample at a local point; outside the grid the border values extend.
template <class T> double sampleBilinear(const Grid<T>& g, double xM, double yM) {
  const GridSpec& s = g.spec();
  const double fc = std::clamp(s.colOf(xM), 0.0, double(s.width - 1));
  const double fr = std::clamp(s.rowOf(yM), 0.0, double(s.height - 1));
  const int c0 = std::min(int(fc), s.width - 2 < 0 ? 0 : s.width - 2);
  const int r0 = std::min(int(fr), s.height - 2 < 0 ? 0 : s.height - 2);
  const int c1 = std::min(c0 + 1, s.width - 1), r1 = std::min(r0 + 1, s.height - 1);
  const double tx = fc - c0, ty = fr - r0;
  const double top = double(g(c0, r0)) * (1 - tx) + double(g(c1, r0)) * tx;
  const double bottom = double(g(c0, r1)) * (1 - tx) + double(g(c1, r1)) * tx;
  return top * (1 - ty) + bottom * ty;
}

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8&) const = default;
};

} // namespace macchia::geo

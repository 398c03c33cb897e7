#pragma once
#include "geo/grid.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace macchia::scatter {

// A uniform grid of cells (4 x the largest radius) over the extent; each cell
// is a list of chunks of four discs. A collision query visits 2 x 2 cells and
// reads one cache line per four discs: the discs of a cell sit together, not
// one scattered node per disc (the survival run queries ~100 M times in
// viability order, spatially random, so every hop used to be a cache miss).
// Inserts into cells no other thread touches may run in parallel.
class SpatialGrid {
public:
  // `capacity`: the most discs that will be inserted between clears.
  SpatialGrid(const geo::GridSpec& extent, double maxRadiusM, std::size_t capacity);
  void clear();
  void insert(float x, float y, float r);
  // Whether a disc at (x, y) of radius r overlaps any inserted disc.
  bool collides(double x, double y, double r) const;
  double cellM() const { return cell_; }

private:
  int cellOf(double x, double y, int& cx, int& cy) const;
  // Cells are stored in 32 x 32 blocks, so the cells of one region share a few
  // memory pages instead of one page per row.
  std::size_t slot(int cx, int cy) const {
    return (std::size_t(cy >> 5) * std::size_t(bx_) + std::size_t(cx >> 5)) * 1024u +
           std::size_t((cy & 31) << 5 | (cx & 31));
  }
  double x0_, y1_, cell_;
  int nx_, ny_, bx_;
  static constexpr int kPerChunk = 4;
  struct alignas(64) Chunk {
    float x[kPerChunk], y[kPerChunk], r[kPerChunk];
    std::int32_t count, next; // discs used here; the cell's older chunk or -1
  };
  std::vector<std::int32_t> head_; // newest chunk of each cell, or -1
  std::unique_ptr<Chunk[]> chunks_;
  std::size_t chunkCapacity_ = 0;
  std::atomic<std::int32_t> used_{0};
};

} // namespace macchia::scatter

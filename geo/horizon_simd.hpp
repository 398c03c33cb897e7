#pragma once
// The AVX2 kernel of geo::skyView, apart so that only it is compiled for AVX2.

namespace macchia::geo {

// One step of one ray for a whole row of cells: the DEM rows the step falls
// between, the row's own heights, the step's column offset, fraction between
// the rows (ty), and distance (m).
struct RiseStep {
  const float* row0;
  const float* row1;
  const float* heights;
  int width;
  double colOffset, ty, d;
  int lastC; // the last column a sample's left neighbour may be (width - 2)
};

// Raises best[c] to the step's rise where it is higher, for cells c in range,
// four at a time, exactly as skyView's scalar loop; returns how many cells
// it did (a multiple of 4; the caller does the rest). Needs width >= 2 and
// cpuHasAvx2(); elsewhere it does none.
int steepestRiseStepAvx2(const RiseStep& step, double* best);

} // namespace macchia::geo

#pragma once
// `macchia merge JOB -o OUT` (issue 38, docs/tiling.md): one island's GIS
// layers over the tiles' own files, nothing copied that need not be: GDAL VRT
// mosaics of the rasters, OGR union layers of the plants and buildings, the
// coast whole from the global pass, and report.json with the island's figures
// (sums where they sum, recomputed where they do not) and each tile's own.
#include <filesystem>
#include <string>
#include <vector>

namespace macchia::app {

struct MergeResult {
  std::filesystem::path dir;
  std::vector<std::string> files;
  std::size_t tiles = 0;
};

// Throws InputError naming the tiles not built (no tile.json marker).
MergeResult mergeJob(const std::filesystem::path& job, const std::filesystem::path& out,
                     bool force);

} // namespace macchia::app

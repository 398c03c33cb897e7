#pragma once
// `macchia build SCENE --tile ID --plan JOB -o DIR` (issue 38, docs/tiling.md):
// one tile of a planned island. The whole island's stages come from the plan
// (JOB/inputs/ID.bin, cut to the tile's halo); the cover is scattered over core
// and halo and kept in the core; everything else runs over the core. The
// bundle is a bundle of the core, with report.json "tile".
#include "pipeline/build.hpp"
#include "pipeline/tile_input.hpp"

#include <filesystem>
#include <string>

namespace macchia {

// The cover a tile keeps: scattered over its halo, cut to its core.
std::optional<Scattering> scatterTile(const Scene& scene, const TileInput& in);

// The tile's start: its input cut to the core, with its cover.
TileStart tileStart(const Scene& scene, const TileInput& in);

// The key a finished tile's marker (DIR/tile.json) holds: this build of
// Macchia, the scene's stage settings and file, and the tile's input (its key
// in plan.json). A tile whose marker matches is not built again.
std::uint64_t tileKey(const Scene& scene, std::uint64_t inputKey);

struct TileBuild {
  BuildResult build;    // empty files when skipped
  bool skipped = false; // DIR held this tile, built from the same inputs
};

// Reads JOB/plan.json and the tile's input; throws InputError for a tile the
// plan does not hold, a plan of another scene or a damaged input.
TileBuild buildTile(const Scene& scene, const std::filesystem::path& job, const std::string& id,
                    const std::filesystem::path& dir, BuildOptions options);

} // namespace macchia

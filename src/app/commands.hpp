#pragma once
#include "geo/grid.hpp"

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace macchia::app {

// Each subcommand registers its options and a callback that returns the exit code.
void addInfoCommand(CLI::App& app, int& exitCode);
void addBuildCommand(CLI::App& app, int& exitCode);
void addPlanCommand(CLI::App& app, int& exitCode);
void addRunCommand(CLI::App& app, int& exitCode);
void addClassifyCommand(CLI::App& app, int& exitCode);
// `mesh` reads PNG heightmaps itself and any other raster through this.
using HeightmapLoader = std::function<geo::Grid<float>(const std::string& path, double cellM)>;
void addMeshCommand(CLI::App& app, int& exitCode, HeightmapLoader loadOther);
// A GDAL raster in metres as a heightmap (macchia-app's loader for `mesh`).
geo::Grid<float> loadRasterHeightmap(const std::string& path, double cellM);
// Runs a parsed command line: bad input or data is one clear line and exit 2,
// a failed write exit 3.
int runCommandLine(CLI::App& app, int argc, char** argv, const int& exitCode);
// main() of a program that runs one command (macchia-mesh, macchia-classify).
int runSingleCommand(int argc, char** argv,
                     const std::function<void(CLI::App&, int& exitCode)>& addCommand);
void addRenderCommand(CLI::App& app, int& exitCode);
void addViewCommand(CLI::App& app, int& exitCode);
void addCompareCommand(CLI::App& app, int& exitCode);
void addWalkCommand(CLI::App& app, int& exitCode);
void addTestIslandCommand(CLI::App& app, int& exitCode);
void addExportTilesCommand(CLI::App& app, int& exitCode);
void addSceneCommand(CLI::App& app, int& exitCode);
void addInitCommand(CLI::App& app, int& exitCode);

} // namespace macchia::app

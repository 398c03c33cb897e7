#pragma once
#include <CLI/CLI.hpp>

namespace macchia::app {

// Each subcommand registers its options and a callback that returns the exit code.
void addInfoCommand(CLI::App& app, int& exitCode);
void addBuildCommand(CLI::App& app, int& exitCode);
void addClassifyCommand(CLI::App& app, int& exitCode);
void addMeshCommand(CLI::App& app, int& exitCode);
void addRenderCommand(CLI::App& app, int& exitCode);
void addViewCommand(CLI::App& app, int& exitCode);
void addCompareCommand(CLI::App& app, int& exitCode);
void addWalkCommand(CLI::App& app, int& exitCode);
void addTestIslandCommand(CLI::App& app, int& exitCode);
void addExportTilesCommand(CLI::App& app, int& exitCode);

} // namespace macchia::app

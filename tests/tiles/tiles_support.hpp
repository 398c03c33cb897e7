#pragma once
// Shared by the tiles tests: the sample's tileset, and a shell command's output.
#include <filesystem>
#include <string>

namespace macchia::test {

// The sample bundle's tileset, exported once per process (a fresh folder).
const std::filesystem::path& sampleTiles();
// A shell command's stdout and stderr; "FAILED(status): ..." when it exits non-zero.
std::string run(const std::string& cmd);

} // namespace macchia::test

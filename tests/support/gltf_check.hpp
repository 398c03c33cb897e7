#pragma once
// Runs the Khronos glTF validator (tools/gltf-validator, installed by
// scripts/install-deps) on a file; returns its JSON report.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace macchia::test {

nlohmann::json validateGltf(const std::filesystem::path& file);

} // namespace macchia::test

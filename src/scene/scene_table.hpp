#pragma once
// The scene from a parsed TOML table (the editor edits the table, then re-reads it).
#include "io/toml_table.hpp"
#include "scene/scene.hpp"

#include <filesystem>

namespace macchia {

// A scene from an already parsed (or edited) TOML table; `file` anchors relative paths.
Scene loadSceneTable(const toml::table& root, const std::filesystem::path& file);

} // namespace macchia

namespace macchia::scene {
using io::parseTomlFile;
using io::TomlTable;
} // namespace macchia::scene

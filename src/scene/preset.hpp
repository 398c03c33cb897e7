#pragma once
// Presets: the defaults a scene starts from ([scene] preset, docs/scene.md
// "Presets"), shipped as TOML data files (scene/presets/) compiled in.
//
// A scene file is laid over its preset: a table merges key by key (the file's
// keys win), any other value the file gives (a number, a string, an array, a
// list of tables such as [[classes]]) replaces the preset's whole. Every node
// keeps where it came from: the file's line, or "preset NAME:LINE".
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

namespace macchia::scene {

inline constexpr const char* kDefaultPreset = "mediterranean";

// The presets there are, "none" first (nothing but the file).
std::vector<std::string> presetNames();

// The preset's own table, parsed afresh so that its nodes say where they come
// from ("none": empty). Throws InputError naming `where` and the presets there
// are for an unknown name.
toml::table presetTable(const std::string& name, const std::string& where);

// The name a scene file's table asks for ([scene] preset, else the default).
std::string presetOf(const toml::table& file, const std::string& path);

// Whether `source` (a node's source path) is a preset's, and the cover of the
// class named `name` in preset `preset` ("" when it has none): a preset's
// class factor naming a class the scene does not have takes that cover's
// classes instead (a scene may replace the preset's [[classes]]).
bool isPresetSource(const std::string& source);
std::string presetClassCover(const std::string& preset, const std::string& name);

// The built-in land-cover code tables (scene/presets/landcover_codes.toml).
toml::table landcoverCodeTables();
// The built-in OpenStreetMap land-use table (scene/presets/osm_landuse.toml).
toml::table osmLanduseTable();

// `over` laid over `base` (see above). Both are moved from: toml++ keeps a
// node's source (file and line, for messages) when it moves, not when it copies.
toml::table layOver(toml::table&& base, toml::table&& over);

// The scene file's table laid over its preset's: what loadSceneTable reads.
toml::table resolvePreset(toml::table&& file, const std::string& path);

} // namespace macchia::scene

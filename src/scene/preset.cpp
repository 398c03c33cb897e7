#include "scene/preset.hpp"

#include "geo/error.hpp"

#include <algorithm>

namespace macchia::scene {

std::string_view mediterraneanPresetText(); // generated from presets/mediterranean.toml
std::string_view landcoverCodesText();      // generated from presets/landcover_codes.toml
std::string_view osmLanduseText();          // generated from presets/osm_landuse.toml

toml::table osmLanduseTable() {
  return toml::parse(osmLanduseText(), std::string_view("osm land use"));
}

toml::table landcoverCodeTables() {
  return toml::parse(landcoverCodesText(), std::string_view("landcover codes"));
}

std::vector<std::string> presetNames() {
  return {"none", "mediterranean"};
}

toml::table presetTable(const std::string& name, const std::string& where) {
  if (name == "none") return {};
  if (name == "mediterranean")
    return toml::parse(mediterraneanPresetText(), std::string_view("preset mediterranean"));
  std::string known;
  for (const std::string& n : presetNames())
    known += (known.empty() ? "" : ", ") + ("\"" + n + "\"");
  throw InputError(where + " scene.preset: expected one of " + known + ", got \"" +
                   name.substr(0, 64) + "\"");
}

bool isPresetSource(const std::string& source) {
  return source.rfind("preset ", 0) == 0;
}

std::string presetClassCover(const std::string& preset, const std::string& name) {
  const toml::table t = presetTable(preset, "preset");
  if (const toml::array* classes = t["classes"].as_array())
    for (const toml::node& c : *classes)
      if (const toml::table* ct = c.as_table(); ct && (*ct)["name"].value<std::string>() == name)
        return (*ct)["cover"].value_or(std::string());
  return {};
}

std::string presetOf(const toml::table& file, const std::string& path) {
  const toml::node* scene = file.get("scene");
  const toml::node* p = scene && scene->is_table() ? scene->as_table()->get("preset") : nullptr;
  if (!p) return kDefaultPreset;
  const std::string where = path + ":" + std::to_string(p->source().begin.line);
  if (!p->is_string())
    throw InputError(where + " scene.preset: expected a string (\"mediterranean\" or \"none\")");
  const std::string name(p->as_string()->get());
  const auto names = presetNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    presetTable(name, where); // refuses it, naming the presets there are
  return name;
}

toml::table layOver(toml::table&& base, toml::table&& over) {
  toml::table out = std::move(base);
  for (auto&& [key, node] : over) {
    toml::node* mine = out.get(key);
    if (mine && mine->is_table() && node.is_table()) {
      toml::table merged = layOver(std::move(*mine->as_table()), std::move(*node.as_table()));
      out.insert_or_assign(key, std::move(merged));
    } else {
      const toml::key& k = key; // clang 14 cannot capture a structured binding
      node.visit([&out, &k](auto&& n) { out.insert_or_assign(k, std::move(n)); });
    }
  }
  return out;
}

toml::table resolvePreset(toml::table&& file, const std::string& path) {
  const std::string name = presetOf(file, path);
  if (name == "none") return std::move(file);
  return layOver(presetTable(name, path), std::move(file));
}

} // namespace macchia::scene

// `macchia scene SCENE [--toml]`: the scene as a build reads it, laid over its
// preset: every key it sets with its value and where it comes from (the file's
// line or the preset's), as `cmake -LH` or `git config --show-origin` do; or,
// with --toml, the whole as one scene file of its own (preset "none").
#include "app/commands.hpp"
#include "scene/preset.hpp"
#include "scene/scene_table.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace macchia::app {

namespace {

// Where a node was parsed: "scene.toml:12", "preset mediterranean:40".
std::string originOf(const toml::node& n, const std::filesystem::path& file) {
  const auto& s = n.source();
  std::string where = s.path ? *s.path : file.string();
  if (!scene::isPresetSource(where)) where = std::filesystem::path(where).filename().string();
  return s.begin.line ? where + ":" + std::to_string(s.begin.line) : where;
}

// A value as TOML writes it, numbers in their shortest exact form.
std::string valueText(const toml::node& n) {
  if (const auto* d = n.as_floating_point()) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, d->get());
    std::string t(buf, r.ptr);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  }
  if (const auto* a = n.as_array()) {
    std::string t = "[";
    for (std::size_t i = 0; i < a->size(); ++i)
      t += (i ? ", " : "") + valueText(*a->get(i));
    return t + "]";
  }
  if (const auto* tb = n.as_table()) {
    std::string t = "{ ";
    bool first = true;
    for (const auto& [k, v] : *tb) {
      t += (first ? "" : ", ") + std::string(k.str()) + " = " + valueText(v);
      first = false;
    }
    return t + " }";
  }
  std::ostringstream s;
  n.visit([&s](auto&& v) { s << v; });
  return s.str();
}

// A table's keys in the order their lines give (a merged table's keys from
// each source in its own order).
std::vector<std::pair<std::string_view, const toml::node*>> inLineOrder(const toml::table& t) {
  std::vector<std::pair<std::string_view, const toml::node*>> keys;
  for (const auto& [k, v] : t)
    keys.push_back({k.str(), &v});
  std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    const auto &sa = a.second->source(), &sb = b.second->source();
    const std::string pa = sa.path ? *sa.path : "", pb = sb.path ? *sb.path : "";
    return pa != pb ? pa < pb : sa.begin.line < sb.begin.line;
  });
  return keys;
}

// Every leaf under `t` at `prefix`: a table of its own (not an inline one)
// opens its keys, each of an array of such tables by its index.
void listKeys(const toml::table& t, const std::string& prefix, const std::filesystem::path& file,
              std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& [key, nodePtr] : inLineOrder(t)) {
    const toml::node& node = *nodePtr;
    const std::string k = prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
    if (const toml::table* sub = node.as_table(); sub && !sub->is_inline()) {
      listKeys(*sub, k, file, out);
    } else if (const toml::array* a = node.as_array();
               a && !a->empty() && a->is_array_of_tables() && !a->front().as_table()->is_inline()) {
      for (std::size_t i = 0; i < a->size(); ++i)
        listKeys(*a->get(i)->as_table(), k + "[" + std::to_string(i) + "]", file, out);
    } else {
      out.push_back({k + " = " + valueText(node), originOf(node, file)});
    }
  }
}

} // namespace

void addSceneCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand(
      "scene", "Print a scene as a build reads it, laid over its preset: every key it sets, its "
               "value and where it comes from (the file's line, or the preset's)");
  auto path = std::make_shared<std::string>();
  auto asToml = std::make_shared<bool>(false);
  cmd->add_option("SCENE", *path, "A scene file (TOML)")->required();
  cmd->add_flag("--toml", *asToml,
                "Print the whole as one complete scene file (preset \"none\"; its relative paths "
                "start from the scene's folder, as the scene's do)");
  cmd->callback([path, asToml, &exitCode] {
    const std::filesystem::path file(*path);
    toml::table parsed = scene::parseTomlFile(file.string());
    const std::string preset = scene::presetOf(parsed, file.string());
    toml::table resolved = scene::resolvePreset(std::move(parsed), file.string());
    loadSceneTable(resolved, file); // refused here as a build refuses it
    if (*asToml) {
      if (!resolved["scene"].is_table()) resolved.insert("scene", toml::table{});
      resolved["scene"].as_table()->insert_or_assign("preset", "none");
      std::ostringstream text;
      text << toml::toml_formatter{resolved};
      std::printf("# %s laid over the \"%s\" preset (macchia scene --toml): every key it sets, "
                  "as one scene file.\n%s\n",
                  file.filename().c_str(), preset.c_str(), text.str().c_str());
    } else {
      std::vector<std::pair<std::string, std::string>> keys;
      listKeys(resolved, "", file, keys);
      std::size_t width = 0;
      for (const auto& [k, o] : keys)
        width = std::max(width, std::min<std::size_t>(k.size(), 72));
      std::printf("# %s over the \"%s\" preset: each key, its value and where it is set. Keys "
                  "neither sets take their defaults (docs/scene.md).\n",
                  file.filename().c_str(), preset.c_str());
      for (const auto& [k, o] : keys)
        std::printf("%-*s  # %s\n", int(width), k.c_str(), o.c_str());
    }
    exitCode = 0;
  });
}

} // namespace macchia::app

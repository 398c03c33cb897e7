#include "editor/scene_editor.hpp"

#include "geo/error.hpp"
#include "io/output_bundle.hpp"
#include "scene/toml_reader.hpp"

#include <fstream>
#include <optional>
#include <sstream>

namespace macchia::editor {

struct SceneEditor::Table {
  toml::table root;
};

namespace {

toml::node* find(toml::table& root, const std::vector<std::string>& path) {
  toml::node* n = &root;
  for (const std::string& k : path) {
    if (auto* t = n->as_table()) {
      n = t->get(k);
    } else if (auto* a = n->as_array()) {
      const std::size_t i = std::size_t(std::stoul(k));
      n = i < a->size() ? a->get(i) : nullptr;
    } else {
      n = nullptr;
    }
    if (!n) return nullptr;
  }
  return n;
}

double number(const toml::node* n, double fallback) {
  if (!n) return fallback;
  if (auto v = n->value<double>()) return *v;
  return fallback;
}

} // namespace

SceneEditor::SceneEditor(const std::filesystem::path& file)
    : file_(file)
    , table_(std::make_unique<Table>()) {
  table_->root = scene::parseTomlFile(file.string());
  scene_ = std::make_unique<Scene>(loadSceneTable(table_->root, file_));
}

SceneEditor::~SceneEditor() {
  if (job_.valid()) job_.wait();
}

std::vector<EditableParam> SceneEditor::params() const {
  std::vector<EditableParam> out;
  auto& root = table_->root;
  auto add = [&](std::string group, std::string label, std::vector<std::string> path,
                 double fallback, double lo, double hi) {
    out.push_back(
        {std::move(group), std::move(label), path, number(find(root, path), fallback), lo, hi});
  };
  add("Sea", "sea level (m)", {"sea", "sea_level_m"}, scene_->sea.seaLevelM, -5, 20);
  add("Sea", "coastal height h_c (m)", {"sea", "coast_height_m"}, scene_->sea.coastHeightM, 0, 50);
  for (std::size_t i = 0; i < scene_->classify.classes.classes.size(); ++i) {
    const auto& c = scene_->classify.classes.classes[i];
    for (const char* k : {"hue", "sat", "val"}) {
      if (!find(root, {"classes", std::to_string(i), k})) continue;
      const double hi = std::string(k) == "hue" ? 360 : 1;
      add("Classes", c.name + ": " + k + " min", {"classes", std::to_string(i), k, "0"}, 0, 0, hi);
      add("Classes", c.name + ": " + k + " max", {"classes", std::to_string(i), k, "1"}, hi, 0, hi);
    }
  }
  for (std::size_t i = 0; i < scene_->texturing.textures.size(); ++i) {
    const auto& t = scene_->texturing.textures[i];
    add("Textures", t.name + ": tile (m)", {"textures", std::to_string(i), "tile_m"}, t.tileM, 0.5,
        50);
    const toml::node* w = find(root, {"textures", std::to_string(i), "weights"});
    const std::size_t n = w && w->as_array() ? w->as_array()->size() : 0;
    for (std::size_t j = 0; j < n; ++j) {
      const toml::node* p =
          find(root, {"textures", std::to_string(i), "weights", std::to_string(j), "param"});
      const std::string param = p && p->value<std::string>() ? *p->value<std::string>() : "?";
      for (const char* k : {"min", "max"})
        if (find(root, {"textures", std::to_string(i), "weights", std::to_string(j), k}))
          add("Textures", t.name + ": " + param + " " + k,
              {"textures", std::to_string(i), "weights", std::to_string(j), k}, 0,
              param == "slope"    ? 0
              : param == "aspect" ? 0
                                  : -100,
              param == "slope"    ? 90
              : param == "aspect" ? 360
                                  : 3000);
      // The curve's shape: its ramps (fractions of the range) and its points' weights.
      auto key = [&](const char* name, std::optional<std::size_t> k = {}) {
        std::vector<std::string> q{"textures", std::to_string(i), "weights", std::to_string(j),
                                   name};
        if (k) q.push_back(std::to_string(*k));
        return q;
      };
      const toml::node* ramp = find(root, key("ramp"));
      for (std::size_t k = 0; ramp && ramp->as_array() && k < ramp->as_array()->size() && k < 2;
           ++k)
        add("Textures", t.name + ": " + param + " ramp " + (k == 0 ? "low" : "high"),
            key("ramp", k), 0, 0, 1);
      const toml::node* pts = find(root, key("points"));
      for (std::size_t k = 1; pts && pts->as_array() && k < pts->as_array()->size(); k += 2)
        add("Textures", t.name + ": " + param + " point " + std::to_string(k / 2) + " weight",
            key("points", k), 0, 0, 1);
    }
  }
  for (std::size_t i = 0; i < scene_->species.size(); ++i) {
    const auto& d = scene_->species[i].def;
    if (!d.highCover()) continue;
    add("Species", d.name + ": density (/ha)", {"species", std::to_string(i), "density_per_ha"},
        d.densityPerHa, 1, 2000);
    add("Species", d.name + ": radius (m)", {"species", std::to_string(i), "radius_m"}, d.radiusM,
        0.1, 10);
  }
  add("Scatter", "grass density", {"scatter", "grass_density"}, scene_->scatter.grassDensity, 0, 4);
  return out;
}

void SceneEditor::set(const std::vector<std::string>& path, double value) {
  toml::table backup = table_->root;
  toml::node* n = find(table_->root, path);
  if (n) {
    if (n->is_integer() && value == double(std::int64_t(value)))
      *n->as_integer() = std::int64_t(value);
    else if (n->is_integer() || n->is_floating_point()) {
      // Replace in its parent: an integer key may become a float.
      std::vector<std::string> parentPath(path.begin(), path.end() - 1);
      toml::node* parent = parentPath.empty() ? &table_->root : find(table_->root, parentPath);
      if (auto* t = parent->as_table())
        t->insert_or_assign(path.back(), value);
      else if (auto* a = parent->as_array())
        a->replace(a->begin() + std::ptrdiff_t(std::stoul(path.back())), value);
    } else {
      throw InputError("editor: " + path.back() + " is not a number");
    }
  } else if (path.size() == 2) { // a missing key of a top-level table (e.g. [sea])
    auto* t = table_->root.get(path[0]) ? table_->root.get(path[0])->as_table() : nullptr;
    if (!t) {
      table_->root.insert(path[0], toml::table{});
      t = table_->root.get(path[0])->as_table();
    }
    t->insert_or_assign(path[1], value);
  } else {
    throw InputError("editor: no such scene key");
  }
  try {
    auto next = std::make_unique<Scene>(loadSceneTable(table_->root, file_));
    scene_ = std::move(next);
  } catch (...) {
    table_->root = std::move(backup);
    throw;
  }
}

std::string SceneEditor::toml() const {
  std::ostringstream s;
  s << "# Edited in the Macchia viewer.\n" << table_->root << "\n";
  return s.str();
}

void SceneEditor::save(const std::filesystem::path& file) const {
  io::writeFileAtomic(file, toml());
}

void SceneEditor::rebuild(const std::filesystem::path& dir, const cache::StageCache& cache) {
  if (job_.valid()) job_.wait();
  busy_ = true;
  const Scene snapshot = *scene_;
  const std::uint64_t gen = ++generation_;
  job_ = std::async(std::launch::async, [this, snapshot, dir, cache, gen] {
    Finished f;
    f.generation = gen;
    try {
      BuildOptions o;
      o.cache = cache;
      f.result = buildScene(snapshot, dir, o);
    } catch (const std::exception& e) {
      f.error = e.what();
    }
    busy_ = false;
    return f;
  });
}

std::optional<SceneEditor::Finished> SceneEditor::poll() {
  if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return std::nullopt;
  return job_.get();
}

void SceneEditor::wait() {
  if (job_.valid()) job_.wait();
}

} // namespace macchia::editor

#include "app/editor/scene_editor.hpp"

#include "geo/error.hpp"
#include "io/output_bundle.hpp"
#include "scene/preset.hpp"
#include "scene/scene_fields.hpp"
#include "scene/scene_table.hpp"

#include <fstream>
#include <optional>
#include <sstream>

namespace macchia::editor {

// The scene file's own table: what the editor changes and "Save scene" writes
// (only the overrides of its preset). The scene itself is read from it laid
// over its preset.
struct SceneEditor::Table {
  toml::table root;
  toml::table resolved(const std::filesystem::path& file) const {
    toml::table copy = root;
    return scene::resolvePreset(std::move(copy), file.string());
  }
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

} // namespace

SceneEditor::SceneEditor(const std::filesystem::path& file)
    : file_(file)
    , table_(std::make_unique<Table>()) {
  table_->root = scene::parseTomlFile(file.string());
  scene_ = std::make_unique<Scene>(loadSceneTable(table_->resolved(file_), file_));
}

SceneEditor::~SceneEditor() {
  if (job_.valid()) job_.wait();
}

namespace {

// The panel's numbers: every field the scene's field lists offer, where the
// scene file's table has it (or it is a key of a top-level table, which set()
// can add).
class OfferWalker : public scene::FieldWalker<OfferWalker> {
public:
  OfferWalker(toml::table& root, std::vector<EditableParam>& out)
      : root_(root)
      , out_(out) {}
  template <class T> void onLeaf(T& value, const scene::Offer& offer, bool copy) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (copy || !offer.offered()) return;
      if (path().size() != 2 && !find(root_, path())) return;
      const std::string name = elementName();
      std::string g = group();
      g = g == "sea"        ? "Sea"
          : g == "classes"  ? "Classes"
          : g == "textures" ? "Textures"
          : g == "species"  ? "Species"
          : g == "scatter"  ? "Scatter"
                            : g;
      out_.push_back({g, name.empty() ? offer.label : name + ": " + offer.label, path(),
                      double(value), offer.lo, offer.hi});
    }
  }
  void onFile(std::filesystem::path&) {}
  template <class T> void onOptional(std::optional<T>&) {}
  template <class T> void onList(std::vector<T>&) {}

private:
  toml::table& root_;
  std::vector<EditableParam>& out_;
};

} // namespace

std::vector<EditableParam> SceneEditor::params() const {
  std::vector<EditableParam> out;
  Scene s = *scene_;                              // the walk takes fields by reference
  toml::table resolved = table_->resolved(file_); // keys the preset gives are offered too
  OfferWalker w(resolved, out);
  fields(w, s.sea);
  fields(w, s.classify);
  fields(w, s.texturing);
  fields(w, s.scatter);
  fields(w, s.mesh);
  return out;
}

void SceneEditor::set(const std::vector<std::string>& path, double value) {
  if (path.empty()) throw InputError("editor: no such scene key");
  toml::table backup = table_->root;
  toml::table& root = table_->root;
  if (!find(root, path)) {
    // A key of the preset's: the file takes over a list whole (a list
    // replaces the preset's), a table's key by key.
    const toml::table resolved = table_->resolved(file_);
    const toml::node* top = resolved.get(path[0]);
    if (top && top->is_array() && !root.get(path[0])) root.insert(path[0], *top->as_array());
  }
  toml::node* n = find(root, path);
  if (n) {
    if (n->is_integer() && value == double(std::int64_t(value)))
      *n->as_integer() = std::int64_t(value);
    else if (n->is_integer() || n->is_floating_point()) {
      // Replace in its parent: an integer key may become a float.
      std::vector<std::string> parentPath(path.begin(), path.end() - 1);
      toml::node* parent = parentPath.empty() ? &root : find(root, parentPath);
      if (auto* t = parent->as_table())
        t->insert_or_assign(path.back(), value);
      else if (auto* a = parent->as_array())
        a->replace(a->begin() + std::ptrdiff_t(std::stoul(path.back())), value);
    } else {
      throw InputError("editor: " + path.back() + " is not a number");
    }
  } else {
    // A missing key of a table (e.g. [sea], [classify.haze]): made, with its tables.
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < path.size() && t; ++i) {
      if (!t->get(path[i])) t->insert(path[i], toml::table{});
      t = t->get(path[i])->as_table();
    }
    if (!t) throw InputError("editor: no such scene key");
    t->insert_or_assign(path.back(), value);
  }
  try {
    auto next = std::make_unique<Scene>(loadSceneTable(table_->resolved(file_), file_));
    scene_ = std::move(next);
  } catch (...) {
    table_->root = std::move(backup);
    throw;
  }
}

std::string SceneEditor::toml() const {
  std::ostringstream s;
  // Only what differs from the preset: the file's own keys, edited.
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

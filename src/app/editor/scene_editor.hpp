#pragma once
// Live editing of a scene (the viewer's panel model): numbers in the scene's
// TOML are changed in place, the scene is re-read (and so re-validated) from
// the edited table, rebuilt in the background through the stage cache, and
// saved back as TOML. GL-free, so tests drive it headless.
#include "pipeline/build.hpp"
#include "scene/scene.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace macchia::editor {

struct EditableParam {
  std::string group;             // "Sea", "Classes", "Textures", "Species", ...
  std::string label;             // e.g. "maquis: val max"
  std::vector<std::string> path; // keys and array indices into the TOML
  double value = 0, lo = 0, hi = 1;
};

class SceneEditor {
public:
  explicit SceneEditor(const std::filesystem::path& sceneFile);
  ~SceneEditor();

  // The numbers the panel offers, read from the current table.
  std::vector<EditableParam> params() const;
  // Changes one number; throws InputError when the edited scene is invalid
  // (the change is then undone).
  void set(const std::vector<std::string>& path, double value);
  const Scene& scene() const { return *scene_; }
  // Writes the edited scene as TOML (atomically).
  void save(const std::filesystem::path& file) const;
  std::string toml() const;

  // Builds the current scene into `bundleDir` on a background thread; a build
  // already running finishes first. poll() returns a finished build once.
  void rebuild(const std::filesystem::path& bundleDir, const cache::StageCache& cache);
  struct Finished {
    BuildResult result;
    std::string error; // non-empty: the build failed with this message
    std::uint64_t generation = 0;
  };
  std::optional<Finished> poll();
  bool building() const { return busy_; }
  // Blocks until the running build (if any) is done; then poll() has it.
  void wait();

private:
  struct Table;
  std::filesystem::path file_;
  std::unique_ptr<Table> table_;
  std::unique_ptr<Scene> scene_;
  std::future<Finished> job_;
  std::atomic<bool> busy_{false};
  std::uint64_t generation_ = 0;
};

} // namespace macchia::editor

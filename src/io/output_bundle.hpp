#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace macchia::io {

// An output folder Macchia owns (a build's bundle, a comparison, a walk),
// written atomically and swapped in whole: files go to a staging folder beside
// DIR, and commit() moves the old DIR aside, renames the staging folder to DIR
// and deletes the old one, so DIR never mixes two runs and a file of an older
// run (a removed texture's splat) never stays. A run that fails (or throws, or
// is killed) leaves DIR as it was; its staging folder, locked while the run
// lives, is removed by the next run into the same place.
//
// DIR carries a marker file, `.macchia`, naming the kind of output. An
// existing DIR is replaced only when it holds the same marker, is empty, or
// `force` is set: a folder of a user's own files is never replaced unasked.
class OutputBundle {
public:
  // `kind`: "bundle", "compare" or "walk" (the marker's content).
  OutputBundle(std::filesystem::path dir, std::string kind = "bundle", bool force = false);
  ~OutputBundle();
  OutputBundle(const OutputBundle&) = delete;
  OutputBundle& operator=(const OutputBundle&) = delete;

  // Where to write `name` (relative, may contain folders) before commit.
  std::string path(const std::string& name);
  void commit();
  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<std::string>& files() const { return files_; }

  static constexpr const char* kMarker = ".macchia";

private:
  std::filesystem::path dir_, staging_;
  std::string kind_;
  bool force_ = false;
  int lockFd_ = -1;
  std::vector<std::string> files_;
  bool committed_ = false;
};

// Whether `dir` is an output of `kind` that a new run may replace (see above).
bool replaceableOutput(const std::filesystem::path& dir, const std::string& kind);

// Writes a text file atomically (temp + rename) — for files outside a bundle.
// Failures are OutputErrors naming the path and the OS error.
void writeFileAtomic(const std::filesystem::path& path, const std::string& contents);

} // namespace macchia::io

#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace macchia::io {

// The output folder of a build, written atomically: files go to a staging
// folder beside DIR and are renamed into DIR only by commit(). A build that
// fails (or throws) leaves DIR as it was.
class OutputBundle {
public:
  explicit OutputBundle(std::filesystem::path dir);
  ~OutputBundle();
  OutputBundle(const OutputBundle&) = delete;
  OutputBundle& operator=(const OutputBundle&) = delete;

  // Where to write `name` (relative, may contain folders) before commit.
  std::string path(const std::string& name);
  void commit();
  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<std::string>& files() const { return files_; }

private:
  std::filesystem::path dir_, staging_;
  std::vector<std::string> files_;
  bool committed_ = false;
};

// Writes a text file atomically (temp + rename) — for files outside a bundle.
void writeFileAtomic(const std::filesystem::path& path, const std::string& contents);

} // namespace macchia::io

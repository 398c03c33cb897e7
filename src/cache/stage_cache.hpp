#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace macchia::cache {

// Stage results on disk, one file per (stage, key). Entries are written to a
// temporary file and renamed, so a reader never sees half an entry; a broken
// entry reads as a miss. The newest few entries per stage are kept.
class StageCache {
public:
  StageCache() = default; // disabled: every lookup misses, nothing is stored
  explicit StageCache(std::filesystem::path dir, int keepPerStage = 6);
  // $MACCHIA_CACHE_DIR, else $XDG_CACHE_HOME/macchia, else ~/.cache/macchia.
  static StageCache defaultLocation();

  bool enabled() const { return !dir_.empty(); }
  const std::filesystem::path& dir() const { return dir_; }
  std::optional<std::vector<char>> get(const std::string& stage, std::uint64_t key) const;
  void put(const std::string& stage, std::uint64_t key, const std::vector<char>& payload) const;

private:
  std::filesystem::path file(const std::string& stage, std::uint64_t key) const;
  void prune(const std::string& stage) const;
  std::filesystem::path dir_;
  int keep_ = 6;
};

} // namespace macchia::cache

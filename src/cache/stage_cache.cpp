#include "cache/stage_cache.hpp"

#include "cache/hasher.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace macchia::cache {

namespace fs = std::filesystem;

namespace {
constexpr char kMagic[8] = {'M', 'C', 'H', 'C', 'A', 'C', 'H', '1'};
}

std::string hex(std::uint64_t v) {
  static const char* d = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4)
    s[std::size_t(i)] = d[v & 15];
  return s;
}

Hasher& Hasher::file(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return u64(~std::uint64_t(0)); // never read a FIFO
  std::ifstream f(p, std::ios::binary);
  std::vector<char> buf(1 << 20);
  std::uint64_t total = 0;
  while (f) {
    f.read(buf.data(), std::streamsize(buf.size()));
    const auto n = std::size_t(f.gcount());
    if (n == 0) break;
    bytes(buf.data(), n);
    total += n;
  }
  return u64(total);
}

StageCache::StageCache(fs::path dir, int keepPerStage)
    : dir_(std::move(dir))
    , keep_(keepPerStage) {}

StageCache StageCache::defaultLocation() {
  if (const char* d = std::getenv("MACCHIA_CACHE_DIR"); d && *d) return StageCache(d);
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return StageCache(fs::path(x) / "macchia");
  if (const char* h = std::getenv("HOME"); h && *h)
    return StageCache(fs::path(h) / ".cache" / "macchia");
  return StageCache();
}

fs::path StageCache::file(const std::string& stage, std::uint64_t key) const {
  return dir_ / (stage + "-" + hex(key) + ".bin");
}

std::optional<std::vector<char>> StageCache::get(const std::string& stage,
                                                 std::uint64_t key) const {
  if (!enabled()) return std::nullopt;
  std::ifstream f(file(stage, key), std::ios::binary);
  if (!f) return std::nullopt;
  char magic[8];
  std::uint64_t storedKey = 0, size = 0;
  f.read(magic, 8);
  f.read(reinterpret_cast<char*>(&storedKey), 8);
  f.read(reinterpret_cast<char*>(&size), 8);
  // The size field must match the file: a damaged one is a miss, not a huge allocation.
  std::error_code sizeEc;
  const std::uintmax_t fileSize = fs::file_size(file(stage, key), sizeEc);
  if (!f || std::memcmp(magic, kMagic, 8) != 0 || storedKey != key || sizeEc || fileSize < 32 ||
      size != fileSize - 32)
    return std::nullopt;
  std::vector<char> payload(size);
  f.read(payload.data(), std::streamsize(size));
  if (std::uint64_t(f.gcount()) != size) return std::nullopt;
  Hasher check;
  check.bytes(payload.data(), payload.size());
  std::uint64_t sum = 0;
  f.read(reinterpret_cast<char*>(&sum), 8);
  if (!f || sum != check.digest()) return std::nullopt;
  std::error_code ec;
  fs::last_write_time(file(stage, key), fs::file_time_type::clock::now(), ec); // recently used
  return payload;
}

void StageCache::put(const std::string& stage, std::uint64_t key,
                     const std::vector<char>& payload) const {
  if (!enabled()) return;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return; // a cache that cannot be written is no error: the build just recomputes
  const fs::path target = file(stage, key);
  const fs::path tmp = target.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    const std::uint64_t size = payload.size();
    Hasher check;
    check.bytes(payload.data(), payload.size());
    const std::uint64_t sum = check.digest();
    f.write(kMagic, 8);
    f.write(reinterpret_cast<const char*>(&key), 8);
    f.write(reinterpret_cast<const char*>(&size), 8);
    f.write(payload.data(), std::streamsize(size));
    f.write(reinterpret_cast<const char*>(&sum), 8);
    if (!f) {
      f.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) fs::remove(tmp, ec);
  prune(stage);
}

void StageCache::prune(const std::string& stage) const {
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(stage + "-", 0) == 0 && n.size() == stage.size() + 1 + 16 + 4 &&
        e.path().extension() == ".bin")
      entries.emplace_back(e.last_write_time(ec), e.path());
  }
  if (int(entries.size()) <= keep_) return;
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = std::size_t(keep_); i < entries.size(); ++i)
    fs::remove(entries[i].second, ec);
}

} // namespace macchia::cache

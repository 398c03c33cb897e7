#include "io/output_bundle.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sys/file.h>
#include <unistd.h>

namespace macchia::io {

namespace fs = std::filesystem;

namespace {

std::string osError(const std::error_code& ec) {
  return ec.message();
}

// ".NAME" + suffix, appended piece by piece (GCC 12 warns falsely on "." + string).
std::string hiddenName(const fs::path& dir, const std::string& suffix) {
  std::string s(".");
  s.append(dir.filename().string()).append(suffix);
  return s;
}

fs::path parentOf(const fs::path& dir) {
  return dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
}

std::string readSmall(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::string s(256, '\0');
  f.read(s.data(), std::streamsize(s.size()));
  s.resize(std::size_t(f.gcount()));
  return s;
}

// Staging folders of earlier runs into the same place whose run is gone (its
// lock is free): a run killed half-way leaves one, and the next run removes it.
void removeStaleStaging(const fs::path& parent, const std::string& prefix) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) != 0 || !e.is_directory(ec)) continue;
    const int fd = ::open((e.path() / ".lock").c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
      ::close(fd);
      if (!free) continue; // a live run holds it
    }
    fs::remove_all(e.path(), ec);
  }
}

} // namespace

bool replaceableOutput(const fs::path& dir, const std::string& kind) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  if (!fs::is_directory(dir, ec)) return false;
  if (fs::is_empty(dir, ec)) return true;
  if (fs::exists(dir / OutputBundle::kMarker, ec))
    return readSmall(dir / OutputBundle::kMarker) == "macchia " + kind + "\n";
  // A bundle from before the marker: its report.json is Macchia's own.
  if (kind == "bundle" && fs::exists(dir / "report.json", ec) &&
      fs::exists(dir / "terrain.glb", ec) && fs::exists(dir / "dem_local.tif", ec)) {
    const std::string head = readSmall(dir / "report.json");
    return head.find("\"scene\"") != std::string::npos &&
           head.find("\"seed\"") != std::string::npos;
  }
  return false;
}

OutputBundle::OutputBundle(fs::path dir, std::string kind, bool force)
    : dir_(std::move(dir))
    , kind_(std::move(kind))
    , force_(force) {
  const fs::path parent = parentOf(dir_);
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError("output: " + dir_.string() + " exists and is not a folder");
  if (!force_ && !replaceableOutput(dir_, kind_))
    throw InputError("output: " + dir_.string() + " is a folder of other files, not a Macchia " +
                     kind_ + ": give an empty or new folder (or --force to replace it)");
  fs::create_directories(parent, ec);
  if (ec) throw OutputError("output: cannot create " + parent.string() + " (" + osError(ec) + ")");
  const std::string prefix = hiddenName(dir_, ".partial-");
  removeStaleStaging(parent, prefix);
  removeStaleStaging(parent, hiddenName(dir_, ".old-"));
  staging_ = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec)
    throw OutputError("output: cannot create " + staging_.string() + " (" + osError(ec) + ")");
  // Held until this object goes: the next run sees the staging folder is alive.
  lockFd_ = ::open((staging_ / ".lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (lockFd_ < 0 || ::flock(lockFd_, LOCK_EX | LOCK_NB) != 0)
    throw OutputError("output: cannot lock " + staging_.string() + " (" + std::strerror(errno) +
                      ")");
}

OutputBundle::~OutputBundle() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  if (lockFd_ >= 0) ::close(lockFd_);
}

std::string OutputBundle::path(const std::string& name) {
  const fs::path p = staging_ / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec)
    throw OutputError("output: cannot create " + p.parent_path().string() + " (" + osError(ec) +
                      ")");
  if (std::find(files_.begin(), files_.end(), name) == files_.end()) files_.push_back(name);
  return p.string();
}

void OutputBundle::commit() {
  std::error_code ec;
  writeFileAtomic(staging_ / kMarker, std::string("macchia ").append(kind_).append("\n"));
  fs::remove(staging_ / ".lock", ec);
  // Re-checked now: the folder may have changed while this run worked.
  if (!force_ && !replaceableOutput(dir_, kind_))
    throw InputError("output: " + dir_.string() + " became a folder of other files during the run");
  const fs::path old = parentOf(dir_) / hiddenName(dir_, ".old-" + std::to_string(::getpid()));
  const bool had = fs::exists(dir_, ec);
  if (had) {
    fs::remove_all(old, ec);
    fs::rename(dir_, old, ec);
    if (ec)
      throw OutputError("output: cannot move the old " + dir_.string() + " aside (" + osError(ec) +
                        ")");
  }
  fs::rename(staging_, dir_, ec);
  if (ec) {
    std::error_code back;
    if (had) fs::rename(old, dir_, back); // the old output stays as it was
    throw OutputError("output: cannot rename " + staging_.string() + " to " + dir_.string() + " (" +
                      osError(ec) + ")");
  }
  committed_ = true;
  if (had) fs::remove_all(old, ec);
}

void writeFileAtomic(const fs::path& path, const std::string& contents) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  try {
    geo::writeWholeFile(tmp.string(), contents.data(), contents.size());
  } catch (const OutputError& e) {
    std::string m = e.what(); // name the file the user knows, not its temporary
    if (const auto at = m.find(tmp.string()); at != std::string::npos)
      m.replace(at, tmp.string().size(), path.string());
    throw OutputError(m);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code rm;
    fs::remove(tmp, rm);
    throw OutputError("output: cannot write " + path.string() + " (" + osError(ec) + ")");
  }
}

} // namespace macchia::io

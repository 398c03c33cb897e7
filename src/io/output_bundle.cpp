#include "io/output_bundle.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <fstream>
#include <unistd.h>

namespace macchia::io {

namespace fs = std::filesystem;

OutputBundle::OutputBundle(fs::path dir)
    : dir_(std::move(dir)) {
  const fs::path parent = dir_.parent_path().empty() ? fs::path(".") : dir_.parent_path();
  if (fs::exists(dir_) && !fs::is_directory(dir_))
    throw InputError("output: " + dir_.string() + " exists and is not a folder");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError("output: cannot create " + parent.string() + " (" + ec.message() + ")");
  std::string name = ".";
  name += dir_.filename().string();
  name += ".partial-" + std::to_string(::getpid());
  staging_ = parent / name;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec)
    throw InputError("output: cannot create " + staging_.string() + " (" + ec.message() + ")");
}

OutputBundle::~OutputBundle() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string OutputBundle::path(const std::string& name) {
  const fs::path p = staging_ / name;
  fs::create_directories(p.parent_path());
  if (std::find(files_.begin(), files_.end(), name) == files_.end()) files_.push_back(name);
  return p.string();
}

void OutputBundle::commit() {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError("output: cannot create " + dir_.string() + " (" + ec.message() + ")");
  for (const std::string& name : files_) {
    const fs::path target = dir_ / name;
    fs::create_directories(target.parent_path(), ec);
    fs::rename(staging_ / name, target, ec);
    if (ec)
      throw InputError("output: cannot move " + name + " into " + dir_.string() + " (" +
                       ec.message() + ")");
  }
  committed_ = true;
}

void writeFileAtomic(const fs::path& path, const std::string& contents) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    f << contents;
    if (!f) throw InputError("output: cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError("output: cannot write " + path.string());
  }
}

} // namespace macchia::io

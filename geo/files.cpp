#include "geo/files.hpp"

#include "geo/error.hpp"

#include <atomic>
#include <cerrno>
#include <cpl_vsi.h>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

namespace macchia::geo {

void writeWholeFile(const std::string& path, const void* data, std::size_t size) {
  // The partial file is removed, but only a regular file (never a device).
  auto fail = [&](int fd, int err) {
    struct stat st {};
    const bool regular = ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
    if (fd >= 0) ::close(fd);
    if (regular) ::unlink(path.c_str());
    throw OutputError("output: cannot write " + path + " (" + std::strerror(err) + ")");
  };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(-1, errno);
  const char* p = static_cast<const char*>(data);
  std::size_t left = size;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(fd, n < 0 ? errno : ENOSPC);
    p += n;
    left -= std::size_t(n);
  }
  if (::close(fd) != 0) fail(-1, errno);
}

void writeGdalMemFile(const std::string& vsimemPath, const std::string& path) {
  for (const std::string& suffix : {std::string(), std::string(".aux.xml")}) {
    const std::string mem = vsimemPath + suffix;
    VSIStatBufL st;
    if (VSIStatL(mem.c_str(), &st) != 0) continue;
    vsi_l_offset length = 0;
    GByte* bytes = VSIGetMemFileBuffer(mem.c_str(), &length, FALSE);
    try {
      writeWholeFile(path + suffix, bytes, std::size_t(length));
    } catch (...) {
      VSIUnlink(vsimemPath.c_str());
      VSIUnlink((vsimemPath + ".aux.xml").c_str());
      throw;
    }
    VSIUnlink(mem.c_str());
  }
}

std::string vsimemName(const std::string& suffix) {
  static std::atomic<unsigned long> next{0};
  return "/vsimem/macchia-out-" + std::to_string(::getpid()) + "-" + std::to_string(next++) +
         suffix;
}

void requireRegularFile(const std::string& path, const char* what) {
  namespace fs = std::filesystem;
  if (path.rfind("/vsi", 0) == 0) return;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec); // follows links; a loop is an error here
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw InputError(std::string(what) + ": cannot read " + path + " (" + ec.message() + ")");
  if (!fs::exists(st)) throw InputError(std::string(what) + ": file not found: " + path);
  if (!fs::is_regular_file(st))
    throw InputError(std::string(what) + ": " + path +
                     " is not a regular file (a folder, FIFO or device)");
}

std::string readRegularFile(const std::string& path, std::uintmax_t maxBytes, const char* what) {
  namespace fs = std::filesystem;
  requireRegularFile(path, what);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size > maxBytes)
    throw InputError(std::string(what) + ": " + path + " is larger than " +
                     std::to_string(maxBytes >> 20) + " MiB");
  std::ifstream f(path, std::ios::binary);
  std::string text(std::size_t(size), '\0');
  if (!f.read(text.data(), std::streamsize(size)))
    throw InputError(std::string(what) + ": cannot read " + path);
  return text;
}

} // namespace macchia::geo

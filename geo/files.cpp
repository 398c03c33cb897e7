#include "geo/files.hpp"

#include "geo/error.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace macchia::geo {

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

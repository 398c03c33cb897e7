#include "town/record_io.hpp"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <sys/stat.h>

namespace macchia::town {

std::string readRecordFile(const std::string& path, const char (&magic)[8], const char* what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(path + ": not a regular file");
  if (std::uint64_t(st.st_size) < 8 + 4 + 8)
    throw InputError(path + ": truncated (shorter than its header)");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open");
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.size() != std::uint64_t(st.st_size)) throw InputError(path + ": cannot read it whole");
  if (std::memcmp(bytes.data(), magic, 8) != 0)
    throw InputError(path + ": not a Macchia " + what + " file (wrong magic)");
  return bytes;
}

std::string recordHeader(const char (&magic)[8], std::uint32_t version, std::uint64_t count) {
  std::string out(magic, 8);
  put(out, version);
  put(out, count);
  return out;
}

std::uint64_t readRecordHeader(Cursor& c, const std::string& path, std::uint32_t version,
                               std::size_t fileBytes, std::size_t minBytes, const char* what) {
  for (int k = 0; k < 8; ++k)
    c.get<char>();
  const auto v = c.get<std::uint32_t>();
  if (v != version)
    throw InputError(path + ": version " + std::to_string(v) + ", expected " +
                     std::to_string(version));
  const auto n = c.get<std::uint64_t>();
  if (n > (fileBytes - (8 + 4 + 8)) / minBytes)
    throw InputError(path + ": says " + std::to_string(n) + " " + what + ", more than it can hold");
  return n;
}

} // namespace macchia::town

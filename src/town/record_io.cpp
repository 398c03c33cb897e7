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

} // namespace macchia::town

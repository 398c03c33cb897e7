#pragma once
// Files from strangers: only regular files are read (a FIFO or a device would
// hang a reader, a folder mislead it), with a size bound where the format has one.
#include <cstdint>
#include <string>

namespace macchia::geo {

// Throws InputError starting with `what` unless `path` is, after following
// links, a regular file (a missing file, a link loop, a FIFO are named as such).
// Paths of GDAL's virtual file systems (/vsi...) are left to GDAL.
void requireRegularFile(const std::string& path, const char* what);

// The bytes of a regular file of at most maxBytes.
std::string readRegularFile(const std::string& path, std::uintmax_t maxBytes, const char* what);

} // namespace macchia::geo

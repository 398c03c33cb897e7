#pragma once
// Files from strangers: only regular files are read (a FIFO or a device would
// hang a reader, a folder mislead it), with a size bound where the format has one.
#include <cstddef>
#include <cstdint>
#include <string>

namespace macchia::geo {

// Throws InputError starting with `what` unless `path` is, after following
// links, a regular file (a missing file, a link loop, a FIFO are named as such).
// Paths of GDAL's virtual file systems (/vsi...) are left to GDAL.
void requireRegularFile(const std::string& path, const char* what);

// Writes `size` bytes to `path` (created or truncated), every write() and the
// close() checked: a full disk or an unwritable folder is an OutputError
// naming the path and the OS error, and the partial file is removed.
void writeWholeFile(const std::string& path, const void* data, std::size_t size);

// Writes what GDAL made in its memory file `vsimemPath` (and its PAM side file
// `vsimemPath`.aux.xml, when there is one) to `path` (and `path`.aux.xml)
// through writeWholeFile, then frees the memory files.
void writeGdalMemFile(const std::string& vsimemPath, const std::string& path);

// A fresh /vsimem/ name for one GDAL output (thread-safe, never reused).
std::string vsimemName(const std::string& suffix);

// The bytes of a regular file of at most maxBytes.
std::string readRegularFile(const std::string& path, std::uintmax_t maxBytes, const char* what);

} // namespace macchia::geo

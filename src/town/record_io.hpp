#pragma once
// The bundle's variable-length record files (footprints.bin, roads.bin):
// little-endian fields appended to a string, and a cursor that reads them
// back with every read checked against what is left (a truncated or damaged
// file is an InputError naming it, never a read past its end).
#include "geo/error.hpp"

#include <cstdint>
#include <cstring>
#include <string>

namespace macchia::town {

template <class T> void put(std::string& out, const T& v) {
  const auto* p = reinterpret_cast<const char*>(&v);
  out.append(p, sizeof(T));
}

class Cursor {
public:
  Cursor(const std::string& path, const std::string& bytes)
      : path_(path)
      , b_(bytes) {}
  template <class T> T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T> void array(T* out, std::size_t n) {
    if (n > (b_.size() - pos_) / sizeof(T)) truncated();
    std::memcpy(static_cast<void*>(out), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  void need(std::size_t n) const {
    if (n > b_.size() - pos_) truncated();
  }
  bool done() const { return pos_ == b_.size(); }
  [[noreturn]] void truncated() const { throw InputError(path_ + ": truncated"); }

private:
  const std::string& path_;
  const std::string& b_;
  std::size_t pos_ = 0;
};

// Reads a whole regular file whose first 8 bytes must be `magic`; throws
// InputError naming it otherwise.
std::string readRecordFile(const std::string& path, const char (&magic)[8], const char* what);

// The header every record file starts with: magic, u32 version, u64 count.
std::string recordHeader(const char (&magic)[8], std::uint32_t version, std::uint64_t count);
// Reads it past the magic: checks the version and that `count` records of at
// least `minBytes` each fit in what is left; returns the count.
std::uint64_t readRecordHeader(Cursor& c, const std::string& path, std::uint32_t version,
                               std::size_t fileBytes, std::size_t minBytes, const char* what);

} // namespace macchia::town

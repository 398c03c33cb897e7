#pragma once
// The stage cache's own binary format: little-endian PODs, length-prefixed
// arrays. Only ever read back by the same build of Macchia (the format
// version is part of every key).
#include "geo/grid.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace macchia::cache {

class Writer {
public:
  template <class T> void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  template <class T> void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod(std::uint64_t(v.size()));
    const auto* p = reinterpret_cast<const char*>(v.data());
    buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod(std::uint64_t(s.size()));
    buf_.insert(buf_.end(), s.begin(), s.end());
  }
  template <class T> void grid(const geo::Grid<T>& g) {
    pod(g.spec());
    const auto v = g.values();
    pod(std::uint64_t(v.size()));
    const auto* p = reinterpret_cast<const char*>(v.data());
    buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<char>& buffer() { return buf_; }

private:
  std::vector<char> buf_;
};

class Reader {
public:
  explicit Reader(const std::vector<char>& b)
      : buf_(b) {}
  template <class T> T pod() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T> std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    needItems(n, sizeof(T)); // before allocating: a damaged count must not ask for terabytes
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), buf_.data() + pos_, n * sizeof(T)); // data() may be null at 0
    pos_ += n * sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(buf_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  template <class T> geo::Grid<T> grid() {
    const auto spec = pod<geo::GridSpec>();
    const auto n = pod<std::uint64_t>();
    if (spec.width < 0 || spec.height < 0 || n != spec.cells())
      throw std::runtime_error("cache: grid size mismatch");
    needItems(n, sizeof(T));
    geo::Grid<T> g(spec);
    if (n) std::memcpy(g.values().data(), buf_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return g;
  }
  // A count of items that follow, each taking at least `minBytesEach` bytes of
  // the entry: a damaged count is a truncated entry, never a huge allocation.
  std::size_t count(std::size_t minBytesEach) {
    const auto n = pod<std::uint64_t>();
    needItems(n, minBytesEach);
    return std::size_t(n);
  }
  bool atEnd() const { return pos_ == buf_.size(); }

private:
  void needItems(std::uint64_t n, std::size_t size) const {
    if (n > (buf_.size() - pos_) / size) throw std::runtime_error("cache: truncated entry");
  }
  void need(std::size_t n) const {
    if (n > buf_.size() - pos_) throw std::runtime_error("cache: truncated entry");
  }
  const std::vector<char>& buf_;
  std::size_t pos_ = 0;
};

} // namespace macchia::cache

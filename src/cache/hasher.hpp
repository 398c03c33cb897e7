#pragma once
#include "geo/noise.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace macchia::cache {

// A 64-bit content hash for stage-cache keys: 8-byte words through SplitMix64's
// mixer, length included. Not cryptographic; collisions between the handful of
// versions of one scene are out of reach.
class Hasher {
public:
  Hasher& bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      word(w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + i, n - i);
    word(tail ^ (std::uint64_t(n) << 56));
    return *this;
  }
  Hasher& str(std::string_view s) { return u64(s.size()).bytes(s.data(), s.size()); }
  Hasher& u64(std::uint64_t v) {
    word(v);
    return *this;
  }
  Hasher& f64(double v) { return u64(std::bit_cast<std::uint64_t>(v)); }
  Hasher& boolean(bool b) { return u64(b ? 1 : 0); }
  // The bytes of a file (its content, not its name or time).
  Hasher& file(const std::filesystem::path& p);
  std::uint64_t digest() const { return geo::mix64(state_ ^ count_); }

private:
  void word(std::uint64_t w) {
    state_ = geo::mix64(state_ ^ w) + 0x9E3779B97F4A7C15ull;
    ++count_;
  }
  std::uint64_t state_ = 0x6D61636368696131ull; // "macchia1"
  std::uint64_t count_ = 0;
};

std::string hex(std::uint64_t v);

} // namespace macchia::cache

// Inputs the fuzz targets (tests/fuzz, scripts/fuzz) found crashing, kept as
// tests: each now gets its clean answer.
#include "cache/stage_codec.hpp"
#include "scene/scene.hpp"

#include <gtest/gtest.h>
#include <stdexcept>

using namespace macchia;

namespace {
std::vector<char> bytes(std::initializer_list<unsigned char> b) {
  return std::vector<char>(b.begin(), b.end());
}
} // namespace

// fuzz_cache: an entry whose first count reads 2^56 (eight bytes) asked the
// allocator for 2^62 bytes of textures. Every count is now checked against what
// the entry still holds.
TEST(FuzzRegressions, aCacheEntryCountBeyondItsBytesIsATruncatedEntry) {
  const auto b = bytes({0, 0, 0, 0, 0, 0, 0, 1});
  EXPECT_THROW(cache::decodeTexturing(b), std::runtime_error);
  EXPECT_THROW(cache::decodeMeshing(b), std::runtime_error);
  EXPECT_THROW(cache::decodeCoast(b), std::runtime_error);
  EXPECT_THROW(cache::decodeScattering(b), std::runtime_error);
  EXPECT_THROW(cache::decodeGeoreferenced(b), std::runtime_error);
  EXPECT_THROW(cache::decodeClassification(b, ClassifyOptions{}), std::runtime_error);
}

#include "classify/classifier_simd.hpp"

#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define MACCHIA_HAS_AVX2_KERNEL 1
#endif

namespace macchia::classify::detail {

#ifdef MACCHIA_HAS_AVX2_KERNEL

// Eight pixels' keys in SIMD (the per-pixel shifts and masks were most of the
// scalar loop's work); the two table loads per pixel stay scalar, as
// vpgatherdd is slower than eight loads on the CPUs measured.
__attribute__((target("avx2"))) int classifyRowAvx2(const std::uint8_t* rgb, int width,
                                                    std::array<std::uint8_t, 3> subtract,
                                                    const std::uint16_t* top,
                                                    const std::uint8_t* leaves, std::uint8_t* out) {
  // Pixels 0-3 from the first 12 bytes of a 16-byte load, 4-7 from the next
  // 12: each pixel into one 32-bit lane as r | g << 8 | b << 16.
  const __m256i spread = _mm256_setr_epi8(0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1, 0,
                                          1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1);
  const __m256i minus = _mm256_set1_epi32(int(subtract[0] | subtract[1] << 8 | subtract[2] << 16));
  alignas(32) std::uint32_t cube[8], place[8];
  int c = 0;
  for (; c + 10 <= width; c += 8, rgb += 24) {
    __m256i v = _mm256_set_m128i(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rgb + 12)),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(rgb)));
    v = _mm256_subs_epu8(_mm256_shuffle_epi8(v, spread), minus);
    // (r >> 3) << 10 | (g >> 3) << 5 | b >> 3, as Classifier::keyPart.
    const __m256i k = _mm256_or_si256(
        _mm256_or_si256(_mm256_slli_epi32(_mm256_and_si256(v, _mm256_set1_epi32(0xF8)), 7),
                        _mm256_and_si256(_mm256_srli_epi32(v, 6), _mm256_set1_epi32(0x3E0))),
        _mm256_and_si256(_mm256_srli_epi32(v, 19), _mm256_set1_epi32(0x1F)));
    // (r & 7) << 6 | (g & 7) << 3 | b & 7.
    const __m256i p = _mm256_or_si256(
        _mm256_or_si256(_mm256_slli_epi32(_mm256_and_si256(v, _mm256_set1_epi32(7)), 6),
                        _mm256_and_si256(_mm256_srli_epi32(v, 5), _mm256_set1_epi32(0x38))),
        _mm256_and_si256(_mm256_srli_epi32(v, 16), _mm256_set1_epi32(7)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(cube), k);
    _mm256_store_si256(reinterpret_cast<__m256i*>(place), p);
    std::uint64_t eight = 0;
    for (int j = 0; j < 8; ++j)
      eight |= std::uint64_t(leaves[std::uint32_t(top[cube[j]]) << 9 | place[j]]) << (8 * j);
    std::memcpy(out + c, &eight, 8);
  }
  return c;
}

#else

int classifyRowAvx2(const std::uint8_t*, int, std::array<std::uint8_t, 3>, const std::uint16_t*,
                    const std::uint8_t*, std::uint8_t*) {
  return 0;
}

#endif

} // namespace macchia::classify::detail

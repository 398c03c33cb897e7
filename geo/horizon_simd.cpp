#include "geo/horizon_simd.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>

namespace macchia::geo {

// Doubles as the scalar loop has them, no fused multiply-add (not enabled
// here): every lane rounds exactly as skyView's scalar code.
__attribute__((target("avx2"))) int steepestRiseStepAvx2(const RiseStep& s, double* best) {
  const int w = s.width;
  if (w < 2) return 0;
  const __m256d dc = _mm256_set1_pd(s.colOffset), maxC = _mm256_set1_pd(double(w - 1));
  const __m256d one = _mm256_set1_pd(1.0), ty = _mm256_set1_pd(s.ty),
                notTy = _mm256_set1_pd(1 - s.ty), d = _mm256_set1_pd(s.d),
                enough = _mm256_set1_pd(1e9), zero = _mm256_setzero_pd();
  const __m128i lastC = _mm_set1_epi32(s.lastC), lanes = _mm_setr_epi32(0, 1, 2, 3);
  int c = 0;
  for (; c + 4 <= w; c += 4) {
    const __m128i cs = _mm_add_epi32(_mm_set1_epi32(c), lanes);
    const __m256d fc = _mm256_add_pd(_mm256_cvtepi32_pd(cs), dc);
    __m256d b = _mm256_loadu_pd(best + c);
    // In range and not yet past `enough`: !(fc < 0 || fc > maxC || b > 1e9).
    const __m256d active = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(fc, zero, _CMP_GE_OQ), _mm256_cmp_pd(fc, maxC, _CMP_LE_OQ)),
        _mm256_cmp_pd(b, enough, _CMP_LE_OQ));
    const int on = _mm256_movemask_pd(active);
    if (!on) continue;
    // Truncation as int(fc); inactive lanes clamped into the row for loading.
    const __m128i c0 =
        _mm_max_epi32(_mm_min_epi32(_mm256_cvttpd_epi32(fc), lastC), _mm_setzero_si128());
    const __m256d tx = _mm256_sub_pd(fc, _mm256_cvtepi32_pd(c0));
    __m128 a0, a1, b0, b1;
    const int first = _mm_cvtsi128_si32(c0);
    if (on == 0xF && _mm_movemask_epi8(_mm_cmpeq_epi32(
                         c0, _mm_add_epi32(_mm_set1_epi32(first), lanes))) == 0xFFFF) {
      // Four neighbouring columns (the common case): plain loads. The last
      // lane's right neighbour is column first + 4 <= lastC + 1 = w - 1.
      a0 = _mm_loadu_ps(s.row0 + first);
      a1 = _mm_loadu_ps(s.row0 + first + 1);
      b0 = _mm_loadu_ps(s.row1 + first);
      b1 = _mm_loadu_ps(s.row1 + first + 1);
    } else {
      a0 = _mm_i32gather_ps(s.row0, c0, 4);
      a1 = _mm_i32gather_ps(s.row0 + 1, c0, 4);
      b0 = _mm_i32gather_ps(s.row1, c0, 4);
      b1 = _mm_i32gather_ps(s.row1 + 1, c0, 4);
    }
    const __m256d notTx = _mm256_sub_pd(one, tx);
    const __m256d top = _mm256_add_pd(_mm256_mul_pd(_mm256_cvtps_pd(a0), notTx),
                                      _mm256_mul_pd(_mm256_cvtps_pd(a1), tx));
    const __m256d bottom = _mm256_add_pd(_mm256_mul_pd(_mm256_cvtps_pd(b0), notTx),
                                         _mm256_mul_pd(_mm256_cvtps_pd(b1), tx));
    const __m256d here = _mm256_cvtps_pd(_mm_loadu_ps(s.heights + c));
    const __m256d rise = _mm256_div_pd(
        _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(top, notTy), _mm256_mul_pd(bottom, ty)), here),
        d);
    const __m256d higher = _mm256_and_pd(active, _mm256_cmp_pd(rise, b, _CMP_GT_OQ));
    b = _mm256_blendv_pd(b, rise, higher);
    _mm256_storeu_pd(best + c, b);
  }
  return c;
}

} // namespace macchia::geo

#else

namespace macchia::geo {
int steepestRiseStepAvx2(const RiseStep&, double*) {
  return 0;
}
} // namespace macchia::geo

#endif

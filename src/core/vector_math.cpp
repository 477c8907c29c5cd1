#include "core/vector_math.hpp"

#include <cmath>

namespace fzlmi::internal {

const char* ToString(VectorMathKind k) {
  switch (k) {
    case VectorMathKind::kScalarLibm: return "scalar libm";
    case VectorMathKind::kSse2Lanes: return "libmvec SSE2 (2 lanes)";
    case VectorMathKind::kAvx2Lanes: return "libmvec AVX2 (4 lanes)";
  }
  return "?";
}

VectorMathKind DetectVectorMath() {
#if FZLMI_HAVE_LIBMVEC
  __builtin_cpu_init();  // may run from a static initialiser
  return __builtin_cpu_supports("avx2") ? VectorMathKind::kAvx2Lanes : VectorMathKind::kSse2Lanes;
#else
  return VectorMathKind::kScalarLibm;
#endif
}

#if FZLMI_HAVE_LIBMVEC
__attribute__((target("avx2"))) void Exp4Avx2(const double* x, double* e) {
  _mm256_storeu_pd(e, _ZGVdN4v_exp(_mm256_loadu_pd(x)));
}
__attribute__((target("avx2"))) void SinCos4Avx2(const double* x, double* s, double* c) {
  const __m256d v = _mm256_loadu_pd(x);
  _mm256_storeu_pd(s, _ZGVdN4v_sin(v));
  _mm256_storeu_pd(c, _ZGVdN4v_cos(v));
}
#else
// Without libmvec every variant is the scalar libm (the values of Exp4 and SinCos4).
void Exp4Avx2(const double* x, double* e) {
  for (int k = 0; k < 4; ++k) e[k] = std::exp(x[k]);
}
void SinCos4Avx2(const double* x, double* s, double* c) {
  for (int k = 0; k < 4; ++k) {
    s[k] = std::sin(x[k]);
    c[k] = std::cos(x[k]);
  }
}
#endif

}  // namespace fzlmi::internal

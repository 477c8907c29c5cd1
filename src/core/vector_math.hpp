#pragma once
/// @file
/// sin, cos and exp of two or four arguments at once, by glibc's vector math library (libmvec,
/// the x86_64 vector function ABI). The simulation's hot path needs sin and cos of both joint
/// angles (the arm) and of both reference phases, and four exp() per right-hand side (one per
/// fuzzy input): the scalar sincos() costs about three times a lane of the vector call on this
/// machine (docs/performance.md), because the scalar routine saves and restores the rounding
/// mode on every call.
///
/// Variant: chosen once per process from the CPU (ActiveVectorMath): with AVX2 the four-lane
/// calls (_ZGVdN4v_sin, _ZGVdN4v_cos, _ZGVdN4v_exp), 1.6-4x faster per value than two two-lane
/// SSE calls inside AVX2 code, not faster through Exp4Avx2 / SinCos4Avx2 from baseline code
/// (`bench_sim --benchmark_filter=Libmvec`, docs/performance.md); otherwise the two-lane SSE calls
/// (_ZGVbN2v_*). The two variants do not give the same bits (glibc's AVX2 kernels use FMA), so
/// every caller, scalar or batched (simd_lanes.hpp), goes through the same variant: a two-
/// argument call on an AVX2 machine is a four-lane call with its arguments repeated.
///
/// Values: every lane is computed from its own argument only (the lanes do not interact; the
/// single-argument forms below use lane 0 of a call with the argument in every lane), so
///  - the same argument gives the same value whichever lane and whatever the other lanes hold:
///    a caller that evaluates arguments together and one that evaluates them one by one get the
///    same bits (the fixed-size kernels and the batched lanes rely on it to stay equal to the
///    general paths);
///  - the values differ from the scalar libm's in the last bits: libmvec is accurate to a few
///    ulp (glibc documents at most 4 ulp; tests/core/vector_math_test.cpp measures both
///    variants against long double), the scalar libm to about 0.5 ulp.
/// glibc also picks its own implementation of each variant once per process from the CPU, so
/// results are the same for every run and thread count on one machine. Without glibc on
/// x86_64 (FZLMI_HAVE_LIBMVEC 0) the functions are the scalar std::sin, std::cos, std::exp.

#include <cmath>

#if defined(__x86_64__) && defined(__GLIBC__) && defined(__SSE2__) && !defined(FZLMI_NO_LIBMVEC)
#define FZLMI_HAVE_LIBMVEC 1
#include <immintrin.h>
// The four-lane declarations take 32-byte vectors: only AVX2 functions call them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
extern "C" {
__m128d _ZGVbN2v_sin(__m128d);
__m128d _ZGVbN2v_cos(__m128d);
__m128d _ZGVbN2v_exp(__m128d);
// (declared as AVX2 functions: clang refuses a 32-byte vector argument to a callee that is not)
__attribute__((target("avx2"))) __m256d _ZGVdN4v_sin(__m256d);
__attribute__((target("avx2"))) __m256d _ZGVdN4v_cos(__m256d);
__attribute__((target("avx2"))) __m256d _ZGVdN4v_exp(__m256d);
}
#pragma GCC diagnostic pop
#else
#define FZLMI_HAVE_LIBMVEC 0
#endif

namespace fzlmi::internal {

/// True when the functions below call libmvec (false: scalar libm per lane).
constexpr bool kVectorMath = FZLMI_HAVE_LIBMVEC != 0;

/// Which functions compute sin, cos and exp in this process.
enum class VectorMathKind {
  kScalarLibm,  ///< std::sin, std::cos, std::exp (no libmvec)
  kSse2Lanes,   ///< libmvec's two-lane SSE calls
  kAvx2Lanes,   ///< libmvec's four-lane AVX2 calls
};
const char* ToString(VectorMathKind k);

/// The CPU's answer, read once (vector_math.cpp).
VectorMathKind DetectVectorMath();

/// The variant every call below uses (the same for the whole process).
inline VectorMathKind ActiveVectorMath() {
  static const VectorMathKind kind = DetectVectorMath();
  return kind;
}

/// The four-lane AVX2 calls on four arguments (vector_math.cpp; only with kAvx2Lanes; without
/// libmvec, the scalar libm like every variant).
void Exp4Avx2(const double* x, double* e);
void SinCos4Avx2(const double* x, double* s, double* c);

/// e[k] = exp(x[k]), k = 0..3.
inline void Exp4(const double* x, double* e) {
#if FZLMI_HAVE_LIBMVEC
  if (ActiveVectorMath() == VectorMathKind::kAvx2Lanes) {
    Exp4Avx2(x, e);
    return;
  }
  _mm_storeu_pd(e, _ZGVbN2v_exp(_mm_loadu_pd(x)));
  _mm_storeu_pd(e + 2, _ZGVbN2v_exp(_mm_loadu_pd(x + 2)));
#else
  for (int k = 0; k < 4; ++k) e[k] = std::exp(x[k]);
#endif
}

/// s[k] = sin(x[k]), c[k] = cos(x[k]), k = 0..3.
inline void SinCos4(const double* x, double* s, double* c) {
#if FZLMI_HAVE_LIBMVEC
  if (ActiveVectorMath() == VectorMathKind::kAvx2Lanes) {
    SinCos4Avx2(x, s, c);
    return;
  }
  for (int k = 0; k < 4; k += 2) {
    const __m128d v = _mm_loadu_pd(x + k);
    _mm_storeu_pd(s + k, _ZGVbN2v_sin(v));
    _mm_storeu_pd(c + k, _ZGVbN2v_cos(v));
  }
#else
  for (int k = 0; k < 4; ++k) {
    s[k] = std::sin(x[k]);
    c[k] = std::cos(x[k]);
  }
#endif
}

/// s[k] = sin(x[k]), c[k] = cos(x[k]), k = 0, 1.
inline void SinCos2(const double* x, double* s, double* c) {
#if FZLMI_HAVE_LIBMVEC
  if (ActiveVectorMath() == VectorMathKind::kAvx2Lanes) {
    const double in[4] = {x[0], x[1], x[0], x[1]};
    double so[4], co[4];
    SinCos4Avx2(in, so, co);
    s[0] = so[0];
    s[1] = so[1];
    c[0] = co[0];
    c[1] = co[1];
    return;
  }
  const __m128d v = _mm_loadu_pd(x);
  _mm_storeu_pd(s, _ZGVbN2v_sin(v));
  _mm_storeu_pd(c, _ZGVbN2v_cos(v));
#else
  for (int k = 0; k < 2; ++k) {
    s[k] = std::sin(x[k]);
    c[k] = std::cos(x[k]);
  }
#endif
}

/// e[k] = exp(x[k]), k = 0, 1.
inline void Exp2(const double* x, double* e) {
#if FZLMI_HAVE_LIBMVEC
  if (ActiveVectorMath() == VectorMathKind::kAvx2Lanes) {
    const double in[4] = {x[0], x[1], x[0], x[1]};
    double out[4];
    Exp4Avx2(in, out);
    e[0] = out[0];
    e[1] = out[1];
    return;
  }
  _mm_storeu_pd(e, _ZGVbN2v_exp(_mm_loadu_pd(x)));
#else
  for (int k = 0; k < 2; ++k) e[k] = std::exp(x[k]);
#endif
}

/// exp(x) with the values of Exp2 (lane 0 of a call with x in every lane).
inline double Exp1(double x) {
  const double in[2] = {x, x};
  double out[2];
  Exp2(in, out);
  return out[0];
}

/// sin(x), cos(x) with the values of SinCos2.
inline void SinCos1(double x, double* s, double* c) {
  const double in[2] = {x, x};
  double sv[2], cv[2];
  SinCos2(in, sv, cv);
  *s = sv[0];
  *c = cv[0];
}

}  // namespace fzlmi::internal

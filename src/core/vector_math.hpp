#pragma once
/// @file
/// sin, cos and exp of two arguments at once, by glibc's vector math library (libmvec, the
/// x86_64 vector function ABI: _ZGVbN2v_sin, _ZGVbN2v_cos, _ZGVbN2v_exp, two lanes in an SSE2
/// register). The simulation's hot path needs sin and cos of both joint angles (the arm) and
/// of both reference phases, and four exp() per right-hand side (one per fuzzy input): the
/// scalar sincos() costs about three times a lane of the vector call on this machine
/// (docs/performance.md), because the scalar routine saves and restores the rounding mode on
/// every call.
///
/// Values: every lane is computed from its own argument only (the lanes do not interact; the
/// single-argument forms below use lane 0 of a call with the argument in both lanes), so
///  - the same argument gives the same value whichever lane and whatever the other lane holds:
///    a caller that evaluates two arguments together and one that evaluates them one by one get
///    the same bits (the fixed-size kernels rely on it to stay equal to the general paths);
///  - the values differ from the scalar libm's in the last bits: libmvec is accurate to a few
///    ulp (glibc documents at most 4 ulp; tests/core/vector_math_test.cpp measures it against
///    long double), the scalar libm to about 0.5 ulp.
/// glibc picks the implementation once per process from the CPU (SSE4.1 or a per-lane call of
/// the scalar function on older CPUs), so results are the same for every run and thread
/// count on one machine. Without glibc on x86_64 (FZLMI_HAVE_LIBMVEC 0) the functions are the
/// scalar std::sin, std::cos, std::exp per lane.

#include <cmath>

#if defined(__x86_64__) && defined(__GLIBC__) && defined(__SSE2__) && !defined(FZLMI_NO_LIBMVEC)
#define FZLMI_HAVE_LIBMVEC 1
#include <emmintrin.h>
extern "C" {
__m128d _ZGVbN2v_sin(__m128d);
__m128d _ZGVbN2v_cos(__m128d);
__m128d _ZGVbN2v_exp(__m128d);
}
#else
#define FZLMI_HAVE_LIBMVEC 0
#endif

namespace fzlmi::internal {

/// True when the functions below call libmvec (false: scalar libm per lane).
constexpr bool kVectorMath = FZLMI_HAVE_LIBMVEC != 0;

/// s[k] = sin(x[k]), c[k] = cos(x[k]), k = 0, 1.
inline void SinCos2(const double* x, double* s, double* c) {
#if FZLMI_HAVE_LIBMVEC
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
  _mm_storeu_pd(e, _ZGVbN2v_exp(_mm_loadu_pd(x)));
#else
  for (int k = 0; k < 2; ++k) e[k] = std::exp(x[k]);
#endif
}

/// exp(x) with the values of Exp2 (lane 0 of a call with x in both lanes).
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

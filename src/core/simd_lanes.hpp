#pragma once
/// @file
/// W = 4 doubles in one vector (GCC/Clang vector extensions), one lane per simulation run
/// (sim/batch_simulator.hpp). Arithmetic on V4 is element-wise IEEE arithmetic, so a lane's
/// value is bit for bit the scalar one as long as every operation is the scalar path's, in its
/// order, and no multiply-add is contracted (the code using these types is compiled for a
/// baseline target and for AVX2 without FMA). The functions are always inlined, so that they
/// take the instruction set of the caller (a function with a target attribute).

#include <cstring>

#include "core/vector_math.hpp"

#define FZLMI_LANES_INLINE inline __attribute__((always_inline))

// The helpers take and return 32-byte vectors; they are always inlined (no call, so no ABI
// to change), which GCC's -Wpsabi note does not see.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fzlmi::internal {

constexpr int kLanes = 4;
using V4 = double __attribute__((vector_size(32)));
using M4 = long long __attribute__((vector_size(32)));  ///< a lane mask: all ones or zero

FZLMI_LANES_INLINE V4 Splat(double v) { return V4{v, v, v, v}; }
/// Lane-wise m ? a : b.
FZLMI_LANES_INLINE V4 Sel(M4 m, V4 a, V4 b) { return m ? a : b; }
FZLMI_LANES_INLINE bool Any(M4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

/// Unaligned 32-byte load and store (one instruction each: a load that matches one earlier
/// store is forwarded from it). Through memcpy: an access through a reinterpret_cast vector
/// type is undefined at an address that is not 32-byte aligned (UBSan reports it), and
/// compilers emit the same single unaligned move for the copy.
FZLMI_LANES_INLINE V4 Load4(const double* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
FZLMI_LANES_INLINE void Store4(double* p, V4 v) { std::memcpy(p, &v, sizeof v); }

/// exp, sin and cos of each lane by the variant of vector_math.hpp the scalar path uses, so
/// each lane gets the value its argument gets there (in any lane of any call). kAvx2: the
/// caller is an AVX2 function (batch_simulator.cpp's AVX2 entry points, chosen only on a CPU
/// with AVX2, where ActiveVectorMath() is kAvx2Lanes): the four-lane calls on the vector, by
/// value with GCC; clang refuses a 32-byte vector argument in a function not itself compiled
/// for AVX (these helpers are, until inlined), so there the same functions are called through
/// memory (Exp4Avx2, SinCos4Avx2: the same values; slower, and clang builds only the sanitizer
/// suite). Otherwise through vector_math.hpp's dispatching four-argument functions.
template <bool kAvx2>
FZLMI_LANES_INLINE V4 ExpLanes(V4 x) {
#if FZLMI_HAVE_LIBMVEC && !defined(__clang__)
  if constexpr (kAvx2) return _ZGVdN4v_exp(x);
#endif
  double in[4], out[4];
  std::memcpy(in, &x, sizeof x);
  if constexpr (kAvx2) Exp4Avx2(in, out);
  else Exp4(in, out);
  V4 r;
  std::memcpy(&r, out, sizeof r);
  return r;
}
template <bool kAvx2>
FZLMI_LANES_INLINE void SinCosLanes(V4 x, V4* s, V4* c) {
#if FZLMI_HAVE_LIBMVEC && !defined(__clang__)
  if constexpr (kAvx2) {
    *s = _ZGVdN4v_sin(x);
    *c = _ZGVdN4v_cos(x);
    return;
  }
#endif
  double in[4], so[4], co[4];
  std::memcpy(in, &x, sizeof x);
  if constexpr (kAvx2) SinCos4Avx2(in, so, co);
  else SinCos4(in, so, co);
  std::memcpy(s, so, sizeof so);
  std::memcpy(c, co, sizeof co);
}

}  // namespace fzlmi::internal

#pragma GCC diagnostic pop

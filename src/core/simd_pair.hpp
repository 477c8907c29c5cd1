#pragma once
/// @file
/// Two doubles in one vector register (GCC/Clang vector extensions: SSE2 on x86_64, the
/// target's own registers or pairs of scalars elsewhere). Arithmetic on V2 is element-wise
/// IEEE arithmetic, so a V2 product or sum is bit for bit the two scalar ones; the kernels use
/// it to compute and store values in the pairs their readers load (store-to-load forwarding).

#include <cstring>

namespace fzlmi::internal {

using V2 = double __attribute__((vector_size(16)));

/// Unaligned 16-byte load and store.
inline V2 Load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void Store2(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }

}  // namespace fzlmi::internal

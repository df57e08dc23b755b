#pragma once
// The (x, y) of a Vec2 in one SIMD register (GCC / Clang vector extensions), for the
// per-sub-sphere loops that are bound by their instruction count: one instruction does
// both components. Each lane's arithmetic is the scalar arithmetic (no fused
// multiply-add, -ffp-contract=off), so a kernel written in Lanes gives the same bits as
// its Vec2 form when it keeps the operations in the same order.
#include <cstring>
#include <type_traits>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

using Lanes = double __attribute__((vector_size(16)));

static_assert(sizeof(Vec2) == sizeof(Lanes) && std::is_trivially_copyable_v<Vec2>);
inline Lanes lanes(const Vec2& v) {  // one unaligned load: a Vec2 is two adjacent doubles
  Lanes l;
  std::memcpy(&l, &v, sizeof l);
  return l;
}
inline Lanes lanes(double x, double y) { return Lanes{x, y}; }
inline Lanes splat(double a) { return Lanes{a, a}; }
inline Vec2 vec2(Lanes v) { return {v[0], v[1]}; }
inline void store(Vec2& to, Lanes v) { std::memcpy(static_cast<void*>(&to), &v, sizeof to); }
// (y, x): with a sign pattern, the perpendicular and the cross products, e.g.
// cross(omega, r) = (-omega, omega) * swapped(r).
inline Lanes swapped(Lanes v) { return __builtin_shufflevector(v, v, 1, 0); }
inline Lanes perp_factor(double a) { return Lanes{-a, a}; }
// rotate(v, c, s) of vec2.hpp, lane by lane the same operations.
inline Lanes rotated(Lanes v, double c, double s) { return v * c + swapped(v) * perp_factor(s); }
inline double dot(Lanes a, Lanes b) {
  const Lanes p = a * b;
  return p[0] + p[1];
}

}  // namespace sipdem

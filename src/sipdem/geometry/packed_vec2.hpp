#pragma once
// PackedVec2: a Vec2's (x, y) in one SIMD register (GCC / Clang vector extensions), so one
// instruction does both components in the hot loops: the siphpm update of the sub-spheres, the
// placing and the collision of spheropolygon cores, the velocities at their contacts. Each
// lane does the scalar arithmetic (no fused multiply-add, -ffp-contract=off): a kernel on
// PackedVec2 gives the bits of its Vec2 form when it keeps the operations in order.
#include <cstring>
#include <type_traits>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

using PackedVec2 = double __attribute__((vector_size(16)));  // [0] = x, [1] = y

static_assert(sizeof(Vec2) == sizeof(PackedVec2) && std::is_trivially_copyable_v<Vec2>);
inline PackedVec2 packed(const Vec2& v) {  // one unaligned load: a Vec2 is two adjacent doubles
  PackedVec2 l;
  std::memcpy(&l, &v, sizeof l);
  return l;
}
inline PackedVec2 packed(double x, double y) { return PackedVec2{x, y}; }
inline PackedVec2 splat(double a) { return PackedVec2{a, a}; }
inline Vec2 vec2(PackedVec2 v) { return {v[0], v[1]}; }
inline void store(Vec2& to, PackedVec2 v) { std::memcpy(static_cast<void*>(&to), &v, sizeof to); }
// (y, x): with a sign pattern, the perpendicular and the cross products, e.g.
// cross(omega, r) = (-omega, omega) * swapped(r).
inline PackedVec2 swapped(PackedVec2 v) { return __builtin_shufflevector(v, v, 1, 0); }
inline PackedVec2 perp_factor(double a) { return PackedVec2{-a, a}; }
// perp(v) of vec2.hpp: v turned by +90 degrees.
inline PackedVec2 perp(PackedVec2 v) { return PackedVec2{-v[1], v[0]}; }
// rotate(v, c, s) of vec2.hpp, lane by lane the same operations.
inline PackedVec2 rotated(PackedVec2 v, double c, double s) { return v * c + swapped(v) * perp_factor(s); }
inline double dot(PackedVec2 a, PackedVec2 b) {
  const PackedVec2 p = a * b;
  return p[0] + p[1];
}

}  // namespace sipdem

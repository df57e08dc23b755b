#pragma once
// Where the free sub-spheres of siphpm stand and how they move, as the contact stage
// reads them (the siphpm update writes it, integrate/siphpm.hpp).
//
// A sub-sphere's deviation from its anchor is its host's free response at its offset s
// plus an offset y of its own: dzeta = dzeta_free(s) + y (world.hpp). The free response
// is affine in s, and its s.y part is its s.x part turned by 90 degrees, so the anchor
// plus the free response is one more rotation and scaling of s about a shifted centre:
//     X_i + R(phi_i) s + z0 + s.x z_sx + s.y z_sy = X' + rotate(s, c', s'),
//     X' = X_i + z0,  c' = cos phi_i + z_sx.x,  s' = sin phi_i + z_sx.y,
// and the same for the velocity, u_m + dzeta_dot_free(s) = V' + rotate(s, vc, vs) with
//     V' = V_i + v0,  vc = -Omega_i sin phi_i + v_sx.x,  vs = Omega_i cos phi_i + v_sx.y.
// That is a host's free frame. A sub-sphere with y = 0 (most of them: only those a
// contact force has reached lately carry one, the perturbed ones) is placed from its
// host's free frame alone, exactly as a rigid one is placed from its host's pose. One
// with an offset stands at X' + rotate(s + q, c', s'), with q = R'^-1 y, R' the frame's
// rotation: the update stores s + q as the sub-sphere's placement offset
// (SubSpheres::placement_offset; s itself where y = 0), so the contact stage places every
// sub-sphere the same way, with no test of which kind it is. Its velocity is then
// V' + rotate(s + q, vc, vs) + w with w = y' - rotate(q, vc, vs)
// (FreeSubSphereState::placement_velocity, zero where y = 0): the touching pairs read the
// placement offset they already hold and one more Vec2.
#include <cstdint>
#include <vector>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

// One host's free frame (above). The contact stage reads a host's frame for every
// listed pair: all of it in one cache line.
struct alignas(64) FreeFrame {
  double x, y;    // X', m
  double c, s;    // the scaled rotation of s: cos phi + z_sx.x, sin phi + z_sx.y
  double vx, vy;  // V', m/s
  double vc, vs;  // the velocity map of s: -Omega sin phi + v_sx.x, Omega cos phi + v_sx.y, 1/s
};
using FreeFrames = std::vector<FreeFrame>;

// Where a sub-sphere at placement offset `offset` stands, and how fast it moves (`rate`
// its placement_velocity), by its host's free frame: the one arithmetic of the contact stage
// and of place_subspheres_siphpm, so that a build bins the sub-spheres exactly where the
// contact stage sees them.
inline Vec2 frame_position(const FreeFrame& f, Vec2 offset) {
  const Vec2 r = rotate(offset, f.c, f.s);
  return {f.x + r.x, f.y + r.y};
}
inline Vec2 frame_velocity(const FreeFrame& f, Vec2 offset, Vec2 rate) {
  return Vec2{f.vx, f.vy} + rotate(offset, f.vc, f.vs) + rate;
}

// Each host's perturbed sub-spheres (those with an offset y of their own, or a contact
// force; SubSpheres::perturbed flags them): host i's are sub[sub_begin[i] ..
// sub_begin[i] + count[i]), in no particular order (each one's update is its own). The
// contact stage and the gather add the ones they give a first force, host by host; the
// update drops the ones whose offset has died out. Derived from the flags at every
// neighbour-list build (siphpm.hpp), so it is not saved.
struct PerturbedSubSpheres {
  std::vector<int32_t> count;  // per host
  std::vector<int32_t> sub;    // per sub-sphere slot
};

// What the contact stage needs of the free sub-spheres.
struct FreeMotion {
  FreeFrames frames;
  PerturbedSubSpheres perturbed;
};

}  // namespace sipdem

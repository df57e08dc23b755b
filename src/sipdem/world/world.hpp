#pragma once
// Particle storage as structure of arrays (one contiguous array per field), in the
// paper's terms: hosts Omega_i (the polygons) and their sub-spheres S_{i,m}, with the
// sub-spheres of one host contiguous and each carrying its owner's index.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/geometry/vec2.hpp"
#include "sipdem/world/gravity.hpp"

namespace sipdem {

// siphpm: the free response of one host's sub-spheres, the deviation (dzeta, dzeta_dot)
// a sub-sphere at body-frame offset s would have now had no contact force ever reached
// it (eq. 7 driven by the host's motion alone, from rest on the anchor):
//     dzeta(s) = z0 + s.x z_sx + s.y z_sy,   dzeta_dot(s) = v0 + s.x v_sx + s.y v_sy.
// Eq. 7 is linear and that drive is affine in s, so one such map per host, advanced once
// per step, stands for all of its sub-spheres that no contact force has reached lately
// (siphpm.hpp). The s.y columns are the s.x columns turned by 90 degrees, z_sy =
// perp(z_sx) and v_sy = perp(v_sx), so they are formed where they are used, not stored:
// the update reads and writes every host's map each step, and so it is one cache line.
struct alignas(64) FreeResponse {
  Vec2 z0, z_sx;  // m, and m per m of offset
  Vec2 v0, v_sx;  // m/s, and m/s per m
};

// FreeSubSphereState (siphpm): what a free sub-sphere's update reads and writes while it
// is perturbed, and what the contact stage reads and writes for it where it touches, as
// one cache line: most sub-spheres are not perturbed, so the update and the contact
// stage touch one line per perturbed or touching sub-sphere, not a line in each of four
// arrays that every step streams whole. Zero for every sub-sphere that is not perturbed.
struct alignas(64) FreeSubSphereState {
  // The sums of the last contact stage on the sub-sphere (F_{i,m} of eq. 7), zero
  // between the update, which reads and clears them, and the contact stage, which
  // refills them.
  Vec2 force;        // N
  // Its deviation from the anchor on the border and its rate (eq. 4), the state eq. 7
  // advances, as the offset y from its host's free response: dzeta = dzeta_free(s) + y
  // (siphpm.hpp). y is exactly zero unless the sub-sphere is perturbed, which it is from
  // the contact stage that first gives it a force until its offset has died out.
  Vec2 dzeta;        // y, m
  Vec2 dzeta_rate;   // y', m/s
  // What it adds to its host's free-frame velocity at its placement offset,
  // y' - rotate(R'^-1 y, vc, vs) (free_motion.hpp).
  Vec2 placement_velocity;  // m/s
};

struct Hosts {
  // hot state, SI units
  std::vector<double> x, y;           // centroid X_i, m
  std::vector<double> angle;          // phi_i, rad
  std::vector<double> vx, vy;         // V_i, m/s
  std::vector<double> omega;          // Omega_i, rad/s
  std::vector<double> fx, fy;         // sum of sub-sphere forces + body forces, N
  std::vector<double> torque;         // about the centroid, N m
  std::vector<double> inv_mass;       // 1/M_i, 1/kg
  std::vector<double> inv_inertia;    // 1/I_i, 1/(kg m^2)
  std::vector<int32_t> sub_begin;     // first sub-sphere index
  std::vector<int32_t> sub_count;     // number of sub-spheres
  // cold data
  std::vector<double> mass;           // M_i, kg
  std::vector<double> reach;          // bounding radius about the centroid, m
  std::vector<int32_t> id;            // insertion index, stable across removals
  std::vector<int32_t> layer;         // initial height layer (for colouring), 0 = bottom
  std::vector<int32_t> shape;         // index into World::shapes
  // siphpm only (empty under `rigid`), sized with the sub-spheres' free-motion state:
  std::vector<FreeResponse> free_response;

  size_t size() const { return x.size(); }
};

struct SubSpheres {
  // Where each sub-sphere is and how it moves. Derived from the host poses (and, under
  // siphpm, the deviations below) and brought up to date by sync_subspheres and at every
  // neighbour-list build; a step writes none of them (stepper.hpp).
  std::vector<double> x, y;           // centre x_m, m
  std::vector<double> vx, vy;         // centre velocity, m/s
  std::vector<double> ox, oy;         // body-frame offset s_m from the host centroid, m
  std::vector<double> radius;         // m
  std::vector<int32_t> host;          // owner i
  // The free-motion state, siphpm only: empty under `rigid` (a slaved sub-sphere has no
  // state of its own), sized by allocate_free_state. (Each Vec2 holds x and y side by
  // side, so the update loads and stores it in one instruction, packed_vec2.hpp.)
  std::vector<FreeSubSphereState> free_sub_state;  // force sums, offset and rate, placement velocity
  // (two bytes each, so that a host's fit in one cache line: the contact stage, the
  // gather and the update each touch them at random, for the sub-spheres that touch)
  std::vector<int16_t> touching;      // touching contacts of the last contact stage (as own.force)
  // perturbed: a contact force has reached it lately, so it carries an offset y of its
  // own and is advanced one by one (1); else y = 0 and it follows the free response (0)
  std::vector<int16_t> perturbed;
  // where the contact stage places it from its host's free frame: s + R'^-1 y
  // (free_motion.hpp), the body-frame offset s itself where y = 0. Every listed pair
  // reads it, touching or not, so it is an array of its own.
  std::vector<Vec2> placement_offset;  // m
  // its velocity v_m = u_m + dzeta_dot at the last sub-sphere update, m/s: with
  // restoring_reaction the host's reaction is the R that balances the change of m_p v_m
  // over a step, so the previous value is state (written only with the reaction on).
  std::vector<Vec2> prev_v;
  bool free_state = false;            // the arrays above are allocated (add_host extends them)

  size_t size() const { return x.size(); }
};

// A rigid wall: the points within `radius` of the segment from a to b (a line segment at
// radius 0, a disc where a = b). Walls do not move; a plug is switched off.
struct Wall {
  Vec2 a, b;
  double friction = 0.5;
  bool active = true;
  double radius = 0.0;  // m
};

struct HostShape {
  ShapeDef shape;
  Decoration decoration;
  double mass = 0.0;      // kg
  double inertia = 0.0;   // kg m^2
  // The spheropolygon representation: the core and rounding the contacts use; the
  // decoration is then one proxy sub-sphere at the centroid whose radius is the reach,
  // so the broad phase lists host pairs. Empty core under the sub-sphere representation.
  Spheropolygon spheropolygon;
  int32_t species = 0;    // the mixture's species of this shape (0 without [[species]])
};

// A host shape of the given material: decoration, M = rho A t, I = rho t J (J the polar
// second moment of the area about the centroid).
HostShape make_host_shape(const ShapeDef& shape, double subsphere_diameter, Placement placement, double density,
                          double thickness, CircleCover circle = CircleCover::disc, double spacing = 1.0);

// The same material as a spheropolygon of dilated area A (spheropolygon_of) with its
// proxy sub-sphere. M and I are the polygon's, as for a cover, so only the contact
// geometry differs between the representations.
HostShape make_spheropolygon_host_shape(const ShapeDef& shape, double rounding, double density, double thickness);

struct World {
  Hosts hosts;
  SubSpheres subs;
  std::vector<Wall> walls;
  std::vector<HostShape> shapes;
  Vec2 gravity{0.0, -standard_gravity};  // m/s^2
  double time = 0.0;         // s
};

// Whether some shape's spheropolygon core is cut into several convex pieces (a concave one).
bool has_piece_shapes(const World& w);

// Every per-host and per-sub-sphere array in one fixed order, for code that treats them
// alike (renumbering, checkpoints and their checks); the argument may be const. The base
// arrays of the sub-spheres hold one entry per sub-sphere, the free-motion ones (siphpm)
// one each or none, and so does SubSpheres::free_sub_state, whose fields
// free_sub_state_fields lists. A new field goes into one of these lists and nowhere else.
template <class H>
auto host_doubles(H& h) {
  return std::array{&h.x,  &h.y,      &h.angle,    &h.vx,          &h.vy,   &h.omega, &h.fx,
                    &h.fy, &h.torque, &h.inv_mass, &h.inv_inertia, &h.mass, &h.reach};
}
template <class H>
auto host_ints(H& h) {
  return std::array{&h.sub_begin, &h.sub_count, &h.id, &h.layer, &h.shape};
}
template <class B>
auto base_doubles(B& b) {
  return std::array{&b.x, &b.y, &b.vx, &b.vy, &b.ox, &b.oy, &b.radius};
}
template <class B>
auto base_ints(B& b) {
  return std::array{&b.host};
}
template <class B>
auto free_vec2s(B& b) {
  return std::array{&b.prev_v, &b.placement_offset};
}
template <class B>
auto free_ints(B& b) {
  return std::array{&b.touching, &b.perturbed};
}
// The four vectors of a sub-sphere's own state (FreeSubSphereState), in checkpoint order.
inline constexpr std::array free_sub_state_fields{&FreeSubSphereState::force, &FreeSubSphereState::dzeta,
                                                  &FreeSubSphereState::dzeta_rate,
                                                  &FreeSubSphereState::placement_velocity};
// The four vectors of a free response's two affine maps (as above; the argument may be const).
template <class R>
auto response_maps(R& r) {
  return std::array{&r.z0, &r.z_sx, &r.v0, &r.v_sx};
}

// Sizes the free-motion arrays to every sub-sphere and the free responses to every host:
// at rest on their anchors, none perturbed, placed at their body-frame offsets (siphpm;
// idempotent).
void allocate_free_state(World& w);

// Appends a host of shape s at pose (position, angle) at rest; sub-spheres placed rigidly.
void add_host(World& w, int32_t shape, Vec2 position, double angle, int32_t layer);

// Appends a copy of every host of `src` (same shapes, pose shifted by `offset`, same
// velocities) and of its walls: side-by-side replicas of one scene, for benchmarks that
// scale a settled bed without settling each copy again.
void append_shifted_copy(World& w, const World& src, Vec2 offset);

// Keeps the hosts order[0], order[1], ... (old indices, each at most once) in that order,
// with their sub-spheres, and drops the rest: a removal, a re-sort, or both in one pass.
// Sub-spheres of a host stay contiguous and in host order. Fills sub_map with the new
// index of each old sub-sphere (-1 if dropped), for build_neighbor_list.
void reorder_hosts(World& w, const std::vector<int32_t>& order, std::vector<int32_t>& sub_map);

// cos and sin of a host's angle phi as the engine places its sub-spheres and core. A host
// turns by far less than a degree per step, so phi = phi_0 + delta with phi_0 the nearest
// multiple of 2^-7 rad: cos and sin of phi_0 come from libm (HostRotations keeps them until
// phi_0 changes), those of |delta| <= 2^-8 from their Taylor series to delta^7 (the next
// term is below 1e-20), joined by the angle-addition formulas. Within an ulp or two of libm,
// and a function of phi alone: every path gets the same bits for the same angle.
struct Rotation {
  double cos, sin;
};
inline double rotation_anchor(double angle) { return std::nearbyint(angle * 128.0) * (1.0 / 128.0); }
// The rotation by `angle` from the cos and sin of its anchor (rotation_anchor); angle - anchor
// is exact (Sterbenz).
inline Rotation rotation_from_anchor(double angle, double anchor, double anchor_cos, double anchor_sin) {
  const double d = angle - anchor, d2 = d * d;
  const double sin_d = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0))));
  const double one_less_cos_d = d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)));
  return {anchor_cos - (anchor_cos * one_less_cos_d + anchor_sin * sin_d),
          anchor_sin - (anchor_sin * one_less_cos_d - anchor_cos * sin_d)};
}
inline Rotation host_rotation(double angle) {
  const double anchor = rotation_anchor(angle);
  return rotation_from_anchor(angle, anchor, std::cos(anchor), std::sin(anchor));
}

// host_rotation of every host, shared by the stages that place sub-spheres or cores from the
// host poses (the siphpm update, the contacts), with each host's anchor and its cos and sin
// (NaN: none yet). A cached anchor is right for whichever host finds it, so hosts may be
// removed or re-sorted without clearing it.
struct HostRotations {
  std::vector<double> cos, sin;
  std::vector<double> anchor, anchor_cos, anchor_sin;
};
// Sizes `out` for n hosts.
void size_host_rotations(HostRotations& out, size_t n);
void compute_host_rotations(const Hosts& h, HostRotations& out);
// Host i's entry of `out` (sized for the hosts) from its angle: host_rotation, libm called
// only when the anchor changes.
inline void store_host_rotation(const Hosts& h, size_t i, HostRotations& out) {
  const double angle = h.angle[i], anchor = rotation_anchor(angle);
  if (!(anchor == out.anchor[i])) {
    out.anchor[i] = anchor;
    out.anchor_cos[i] = std::cos(anchor);
    out.anchor_sin[i] = std::sin(anchor);
  }
  const Rotation r = rotation_from_anchor(angle, anchor, out.anchor_cos[i], out.anchor_sin[i]);
  out.cos[i] = r.cos;
  out.sin[i] = r.sin;
}

// Places every sub-sphere of hosts [begin, end) at its anchor X_i + R(phi_i) s_m with the
// anchor's velocity u_m = V_i + Omega_i x R(phi_i) s_m: the `rigid` model's slaving
// (siphpm adds the deviations, sync_subspheres).
void place_subspheres_rigidly(World& w, size_t host_begin, size_t host_end);

}  // namespace sipdem

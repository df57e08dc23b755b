// The dashpots of sub-sphere pairs that touch in parallel (contact.damping), and the time
// step bound of the damped modes (time_step.hpp).
//
// A polygon dropped flat face-down engages the n sub-spheres of the face at once: n springs
// and dashpots in parallel, so under per_subsphere_pair damping the face contact has the
// damping ratio sqrt(n) zeta and restitution e(sqrt(n) zeta) < e, while per_host_pair gives
// each pair eta / sqrt(n) and the contact restitution e, face-down as corner-down, on a
// wall as on a free copy, rigid as siphpm. Drops run without gravity at 0.1 m/s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <numbers>

#include "sipdem/geometry/polygon.hpp"
#include "sipdem/integrate/stepper.hpp"
#include "sipdem/integrate/time_step.hpp"
#include "sipdem/physics/restitution.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"
#include "single_thread.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double kSpeed = 0.1;  // m/s, the approach speed
constexpr double kGap = 2e-5;   // m, the approach starts this far from contact

enum class Target { wall, free_copy };
enum class Contact { face, corner };

struct Drop {
  int sides = 6;
  double e = 0.5;
  Damping damping = Damping::per_host_pair;
  Model model = Model::rigid;
  Target target = Target::wall;
  Contact contact = Contact::face;
  double mu = 0.5;
};

struct DropResult {
  double restitution = 0.0;  // relative normal speed after / before
  int64_t max_pairs = 0;     // most sub-sphere pairs touching at once
  int per_side = 0;          // sub-spheres of one face
  double kinetic_energy_before = 0.0, kinetic_energy_after = 0.0;  // J
};

// The bottom of a host at angle 0 (a flat face down) or pi/sides (a vertex down): the
// cover's envelope reaches r_s beyond the polygon.
double envelope_depth(const ShapeProperties& p, Contact c) {
  return (c == Contact::face ? p.inradius : p.circumradius) + 0.5 * grain::kDs;
}

// Host 0 moves down onto a wall at y = 0 or onto a free copy (host 1) at rest below it,
// turned by pi so that face meets face (a vertex of an odd polygon's top is turned away
// too: the copy shows its bottom face). dt resolves the stiffest contact, n k on M/2.
DropResult drop(const Drop& d) {
  World w;
  w.gravity = {0.0, 0.0};
  const ShapeDef shape{d.sides, grain::kArea};
  w.shapes.push_back(grain::host_shape(shape));
  const ShapeProperties p = shape_properties(shape);
  const HostShape& hs = w.shapes[0];
  const double tilt = d.contact == Contact::face ? 0.0 : pi / d.sides;
  const double drop_y = envelope_depth(p, d.contact) + kGap;
  if (d.target == Target::wall) {
    w.walls.push_back(Wall{{-0.01, 0.0}, {0.01, 0.0}, 0.5, true});
    add_host(w, 0, {0.0, drop_y}, tilt, 0);
  } else {
    add_host(w, 0, {0.0, drop_y + envelope_depth(p, Contact::face)}, tilt, 0);
    add_host(w, 0, {0.0, 0.0}, pi, 0);
  }
  w.hosts.vy[0] = -kSpeed;

  Stepper s;
  s.model = d.model;
  const double zeta = damping_ratio_for_restitution(d.e);
  s.contact = {grain::kK, grain::kK, zeta, zeta, d.mu, d.damping};
  const double stiffest = contact_time(hs.decoration.per_side * grain::kK, 0.5 * hs.mass, 0.0);
  s.dt = stiffest / 400.0;
  s.neighbor.skin = 1e-4;
  s.neighbor.lo = {-0.01, -0.01};
  s.neighbor.hi = {0.01, 0.01};
  if (d.model == Model::siphpm) {
    const double m_p = 0.05 * hs.mass / static_cast<double>(hs.decoration.subspheres.size());
    const double k_r = 10.0 * grain::kK;
    s.siphpm.springs = {{m_p, k_r, 2.0 * std::sqrt(k_r * m_p)}};
    s.siphpm.k_c = grain::kK;
  }
  prepare(w, s);
  DropResult r;
  r.per_side = hs.decoration.per_side;
  const auto relative_vy = [&] { return d.target == Target::wall ? w.hosts.vy[0] : w.hosts.vy[0] - w.hosts.vy[1]; };
  const double v_before = relative_vy();
  const auto kinetic_energy = [&] {
    double ke = 0.0;
    for (size_t i = 0; i < w.hosts.size(); ++i)
      ke += 0.5 * w.hosts.mass[i] * (w.hosts.vx[i] * w.hosts.vx[i] + w.hosts.vy[i] * w.hosts.vy[i]) +
            0.5 / w.hosts.inv_inertia[i] * w.hosts.omega[i] * w.hosts.omega[i];
    return ke;
  };
  r.kinetic_energy_before = kinetic_energy();
  bool touched = false;
  for (int k = 0; k < 2000000; ++k) {
    step(w, s);
    const int64_t pairs = d.target == Target::wall ? s.contacts.wall_contacts : s.contacts.contacts;
    r.max_pairs = std::max(r.max_pairs, pairs);
    touched = touched || pairs > 0;
    if (touched && pairs == 0 && relative_vy() > 0.0) break;  // apart, and moving apart
  }
  EXPECT_TRUE(touched);
  r.restitution = -relative_vy() / v_before;
  r.kinetic_energy_after = kinetic_energy();
  return r;
}

const char* name_of(Contact c) { return c == Contact::face ? "face" : "corner"; }

// per_host_pair: the configured restitution whatever the number of pairs, within 5 %, for
// face- and corner-down drops of each shape on the target, at e = 0.1, 0.5 and 0.9.
void expect_set_restitution(Target target, std::initializer_list<int> shapes, double mu) {
  const char* on = target == Target::wall ? "a wall" : "a copy";
  for (int sides : shapes)
    for (Contact c : {Contact::face, Contact::corner})
      for (double e : {0.1, 0.5, 0.9}) {
        const DropResult r = drop({sides, e, Damping::per_host_pair, Model::rigid, target, c, mu});
        std::printf("  %d sides, %s-down on %s, e = %.1f: %.4f (%lld pairs)\n", sides, name_of(c), on, e,
                    r.restitution, static_cast<long long>(r.max_pairs));
        if (c == Contact::face) {
          EXPECT_EQ(r.max_pairs, r.per_side) << "the whole face touches, sub-sphere to sub-sphere on a copy";
        }
        EXPECT_NEAR(r.restitution, e, 0.05 * e) << sides << " sides, " << name_of(c) << "-down on " << on;
      }
}

TEST(HostPairDamping, DropsOnAWallGiveTheSetRestitution) {
  const SingleThread one;
  expect_set_restitution(Target::wall, {3, 4, 6}, 0.5);
}

// A hexagon's corner lands in the groove between two sub-spheres of the copy's face, whose
// normals lean by asin(s / 2 d_s) = 26 deg, close to atan(0.5): with mu = 0.5 the pairs slip
// and dissipate beyond the dashpots, so mu = 1 keeps friction out of this check.
TEST(HostPairDamping, DropsOnAFreeCopyGiveTheSetRestitution) {
  const SingleThread one;
  expect_set_restitution(Target::free_copy, {4, 6}, 1.0);
}

// siphpm: per_host_pair removes the sqrt(n) effect of the face, which then rebounds as a
// corner (one pair) does. A siphpm pair's own restitution is not the rigid pair's: the
// skin's restoring spring and dashpot act in series with eq. 1 (corner 0.549 at e = 0.5),
// and at e = 0.1 they dominate the rebound (face 0.20, corner 0.03), so e >= 0.5 here.
TEST(HostPairDamping, SiphpmFaceDropsAsItsCorner) {
  const SingleThread one;
  for (double e : {0.5, 0.9}) {
    const DropResult face = drop({6, e, Damping::per_host_pair, Model::siphpm, Target::wall, Contact::face});
    const DropResult corner = drop({6, e, Damping::per_host_pair, Model::siphpm, Target::wall, Contact::corner});
    const DropResult paper = drop({6, e, Damping::per_subsphere_pair, Model::siphpm, Target::wall, Contact::face});
    std::printf("  siphpm hexagon, e = %.1f: face %.4f, corner %.4f (per-sub-sphere-pair face %.4f)\n", e,
                face.restitution, corner.restitution, paper.restitution);
    EXPECT_NEAR(face.restitution, corner.restitution, 0.05 * corner.restitution) << "e = " << e;
    EXPECT_LT(paper.restitution, 0.9 * face.restitution) << "e = " << e;
  }
}

// e = 1: no dashpot, so the face and the corner keep the kinetic energy (to 0.1 %).
TEST(HostPairDamping, ElasticDropsKeepTheKineticEnergy) {
  const SingleThread one;
  for (int sides : {3, 6})
    for (Contact c : {Contact::face, Contact::corner}) {
      const DropResult r = drop({sides, 1.0, Damping::per_host_pair, Model::rigid, Target::free_copy, c, 1.0});
      EXPECT_NEAR(r.kinetic_energy_after, r.kinetic_energy_before, 1e-3 * r.kinetic_energy_before)
          << sides << " sides, " << name_of(c);
    }
}

// per_subsphere_pair (the paper's model): the face is damped with sqrt(n) zeta, so its
// restitution is the no-tension law's e at that damping ratio, within 5 %; the corner keeps e.
TEST(SubspherePairDamping, FaceDropIsDampedBySqrtNZeta) {
  const SingleThread one;
  for (int sides : {3, 4, 6, 10}) {
    const double e = 0.5;
    const DropResult face = drop({sides, e, Damping::per_subsphere_pair, Model::rigid, Target::wall, Contact::face});
    const double expected = restitution_for_damping_ratio(std::sqrt(face.per_side) * damping_ratio_for_restitution(e));
    const DropResult corner =
        drop({sides, e, Damping::per_subsphere_pair, Model::rigid, Target::wall, Contact::corner});
    std::printf("  %d sides: face %.4f (closed form %.4f, n = %d), corner %.4f\n", sides, face.restitution, expected,
                face.per_side, corner.restitution);
    EXPECT_NEAR(face.restitution, expected, 0.05 * expected) << sides << " sides";
    EXPECT_LT(face.restitution, 0.8 * e) << "the face must lose more than the set restitution";
    EXPECT_NEAR(corner.restitution, e, 0.05 * e) << sides << " sides, one pair at the corner";
  }
}

// --- the damped stability bound ----------------------------------------------------------

// A face of n pairs with per_subsphere_pair damping, e = 0.05: the bound of the face mode
// (z = sqrt(n) zeta) is far below the undamped 2 / w; just inside it a face-down drop on
// a free copy keeps its energy below the start, just outside the velocity-Verlet
// iteration grows.
TEST(DampedTimeStep, FaceBoundIsTheStabilityEdge) {
  const SingleThread one;
  const HostShape hs = grain::host_shape(ShapeDef{3, grain::kArea});
  const double zeta = damping_ratio_for_restitution(0.05);
  const TimeStepLimits l =
      time_step_limits({hs.mass, hs.inertia, hs.decoration.max_reach, hs.decoration.per_side, grain::kK, zeta});
  const double w_face = std::sqrt(2.0 * hs.decoration.per_side * grain::kK / hs.mass);
  const double z_face = std::sqrt(static_cast<double>(hs.decoration.per_side)) * zeta;
  EXPECT_DOUBLE_EQ(l.stability_limit, damped_stability_bound(w_face, z_face));
  EXPECT_LT(l.stability_limit, 0.5 * 2.0 / l.w_max) << "the damping must matter here";
  EXPECT_LE(l.dt, 0.5 * l.stability_limit);
  EXPECT_NE(l.stability_mode.find("face"), std::string::npos) << l.stability_mode;

  // The two-step amplification of the face mode, x'' = -w^2 x - 2 z w x' (kick-drift-kick
  // with the dashpot at the half-step velocity), as the engine steps it.
  const auto grows = [&](double dt) {
    double x = 1.0, v = 0.0, a = -w_face * w_face * x;
    for (int k = 0; k < 2000; ++k) {
      const double v_half = v + 0.5 * dt * a;
      x += dt * v_half;
      a = -w_face * w_face * x - 2.0 * z_face * w_face * v_half;
      v = v_half + 0.5 * dt * a;
    }
    return !(std::abs(x) <= 1.0);  // NaN once it overflows
  };
  EXPECT_FALSE(grows(0.98 * l.stability_limit));
  EXPECT_TRUE(grows(1.02 * l.stability_limit));
  EXPECT_TRUE(grows(0.98 * 2.0 / w_face)) << "the old bound 2 / w is unstable at this damping";
}

// per_host_pair keeps the face at zeta: its bound is the wider one.
TEST(DampedTimeStep, HostPairDampingWidensTheFaceBound) {
  const HostShape hs = grain::host_shape(ShapeDef{3, grain::kArea});
  const double zeta = damping_ratio_for_restitution(0.05);
  TimeStepInputs in{hs.mass, hs.inertia, hs.decoration.max_reach, hs.decoration.per_side, grain::kK, zeta};
  const double per_subsphere = time_step_limits(in).stability_limit;
  in.per_host_pair_damping = true;
  EXPECT_GT(time_step_limits(in).stability_limit, 1.5 * per_subsphere);
}

// The e = 0.05 face contact at the auto dt: a triangle dropped face-down on a copy
// rebounds with a finite restitution below the set one (sqrt(n) zeta damps it more).
TEST(DampedTimeStep, LowRestitutionFaceContactAtAutoDtStaysBounded) {
  const SingleThread one;
  World w;
  w.gravity = {0.0, 0.0};
  const ShapeDef shape{3, grain::kArea};
  w.shapes.push_back(grain::host_shape(shape));
  const HostShape& hs = w.shapes[0];
  const ShapeProperties p = shape_properties(shape);
  const double zeta = damping_ratio_for_restitution(0.05);
  const TimeStepLimits l =
      time_step_limits({hs.mass, hs.inertia, hs.decoration.max_reach, hs.decoration.per_side, grain::kK, zeta});
  const double depth = p.inradius + 0.5 * grain::kDs;
  add_host(w, 0, {0.0, 2.0 * depth + kGap}, 0.0, 0);
  add_host(w, 0, {0.0, 0.0}, pi, 0);
  w.hosts.vy[0] = -kSpeed;
  Stepper s;
  s.dt = l.dt;
  s.contact = {grain::kK, grain::kK, zeta, zeta, 0.5, Damping::per_subsphere_pair};
  s.neighbor.skin = 1e-4;
  s.neighbor.lo = {-0.01, -0.01};
  s.neighbor.hi = {0.01, 0.01};
  prepare(w, s);
  double max_overlap = 0.0;
  for (int k = 0; k < 20000; ++k) {
    step(w, s);
    max_overlap = std::max(max_overlap, s.contacts.max_overlap);
  }
  const double v_rel = w.hosts.vy[0] - w.hosts.vy[1];
  EXPECT_TRUE(std::isfinite(v_rel));
  EXPECT_GE(v_rel, 0.0) << "they separate";
  EXPECT_LT(v_rel, 0.05 * kSpeed);
  EXPECT_LT(max_overlap, 0.1 * grain::kDs);
}

}  // namespace
}  // namespace sipdem

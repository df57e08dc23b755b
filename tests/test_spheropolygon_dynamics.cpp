// The spheropolygon representation through the whole stepper (spheropolygon_forces.hpp):
// drops face-down and corner-down on a wall and on a free copy, with no gravity, give the
// configured restitution whatever the number of contacts (damping per host pair), and
// conserve kinetic energy at e = 1; a square resting face-on on a fixed square, or on a
// wall, under gravity tilted to theta sticks below atan(mu) and slides above it with
// a = g (sin theta - mu cos theta) (block on an incline, docs/validation.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>


#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/integrate/stepper.hpp"
#include "sipdem/physics/restitution.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"
#include "single_thread.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
using grain::kArea;
using grain::kDs;
using grain::kK;
constexpr double kRounding = 0.5 * kDs;
constexpr double kG = standard_gravity;
const double kDeq = std::sqrt(4.0 * kArea / pi);

HostShape sphero_shape(int sides) {
  return make_spheropolygon_host_shape({sides, kArea}, kRounding, grain::kDensity, grain::kThickness);
}

// The lowest point of host shape s at angle phi, below its centroid (> 0).
double depth_below(const HostShape& s, double phi) {
  double lowest = 0.0;
  for (Vec2 v : s.spheropolygon.core) lowest = std::min(lowest, rotate(v, phi).y);
  return -lowest + s.spheropolygon.rounding;
}

void configure(Stepper& s, double zeta, double mu, double dt) {
  s.representation = Representation::spheropolygon;
  s.model = Model::rigid;
  s.dt = dt;
  s.contact = {kK, kK, zeta, zeta, mu};
  s.neighbor.skin = kRounding;
  s.neighbor.lo = {-0.02, -0.02};
  s.neighbor.hi = {0.02, 0.02};
}

double kinetic_energy(const World& w) {
  double ke = 0.0;
  for (size_t i = 0; i < w.hosts.size(); ++i)
    if (w.hosts.inv_mass[i] > 0.0)
      ke += 0.5 * w.hosts.mass[i] * (w.hosts.vx[i] * w.hosts.vx[i] + w.hosts.vy[i] * w.hosts.vy[i]) +
            0.5 / w.hosts.inv_inertia[i] * w.hosts.omega[i] * w.hosts.omega[i];
  return ke;
}

enum class Target { wall, free_copy };
enum class Landing { face, corner };

struct Drop {
  double e = 0.0;              // measured restitution
  double ke_ratio = 0.0;       // kinetic energy after / before
  int64_t most_contacts = 0;   // manifold points at once
};

// A host falls at 0.1 m/s (no gravity) face-down (angle 0 puts a side at the bottom) or
// corner-down (turned by pi / n) onto a wall at y = 0 or onto a free copy of itself lying
// face-up, from a gap of 2e-5 m, and is followed until three contact times after touching.
Drop drop(int sides, double e, Landing landing, Target target) {
  const SingleThread one;
  const double v = 0.1, gap = 2e-5;
  World w;
  w.gravity = {0.0, 0.0};
  w.shapes.push_back(sphero_shape(sides));
  const HostShape& s = w.shapes[0];
  const double phi = landing == Landing::face ? 0.0 : pi / sides;
  const double zeta = damping_ratio_for_restitution(e);
  const double m_eff = target == Target::wall ? s.mass : 0.5 * s.mass;
  const double tc = contact_time(kK, m_eff, zeta);
  if (target == Target::wall)
    w.walls.push_back(Wall{{-0.01, 0.0}, {0.01, 0.0}, 0.5, true});
  else  // the copy turned by pi lies face-up, its top face at y = 0 (its bottom at angle 0)
    add_host(w, 0, {0.0, -depth_below(s, 0.0)}, pi, 0);
  add_host(w, 0, {0.0, depth_below(s, phi) + gap}, phi, 0);
  const size_t top = w.hosts.size() - 1;
  w.hosts.vy[top] = target == Target::wall ? -v : -0.5 * v;
  if (target == Target::free_copy) w.hosts.vy[0] = 0.5 * v;
  Stepper st;
  configure(st, zeta, 0.5, tc / 500.0);
  prepare(w, st);
  Drop d;
  const double ke0 = kinetic_energy(w);
  const int steps = static_cast<int>((gap / v + 3.0 * tc) / st.dt);
  for (int k = 0; k < steps; ++k) {
    step(w, st);
    d.most_contacts = std::max(d.most_contacts, st.contacts.contacts + st.contacts.wall_contacts);
  }
  const double v_rel = w.hosts.vy[top] - (target == Target::wall ? 0.0 : w.hosts.vy[0]);
  d.e = v_rel / v;
  d.ke_ratio = kinetic_energy(w) / ke0;
  return d;
}

TEST(SpheropolygonDynamics, FaceAndCornerDropsGiveTheConfiguredRestitution) {
  for (int sides : {3, 4, 6})
    for (Target target : {Target::wall, Target::free_copy})
      for (Landing landing : {Landing::face, Landing::corner})
        for (double e : {0.1, 0.5, 0.9}) {
          const Drop d = drop(sides, e, landing, target);
          const char* what = landing == Landing::face ? "face" : "corner";
          const char* on = target == Target::wall ? "wall" : "copy";
          std::printf("  %d-gon %s on %s, e = %.1f: measured %.4f (%.2f %%), %lld contacts\n", sides, what, on, e,
                      d.e, 100.0 * (d.e / e - 1.0), static_cast<long long>(d.most_contacts));
          // a face lands on two contacts, a corner on one
          EXPECT_EQ(d.most_contacts, landing == Landing::face ? 2 : 1) << sides << " " << what << " " << on;
          EXPECT_NEAR(d.e, e, 0.05 * e) << sides << "-gon " << what << " on " << on;
        }
}

TEST(SpheropolygonDynamics, ElasticDropsConserveKineticEnergy) {
  for (int sides : {3, 4, 6})
    for (Target target : {Target::wall, Target::free_copy})
      for (Landing landing : {Landing::face, Landing::corner}) {
        const Drop d = drop(sides, 1.0, landing, target);
        EXPECT_NEAR(d.ke_ratio, 1.0, 1e-3) << sides << (landing == Landing::face ? " face" : " corner")
                                           << (target == Target::wall ? " on wall" : " on copy");
      }
}

// A square resting face-on on a fixed square (inv_mass = inv_inertia = 0) or on a wall,
// mu = 0.5 on both; gravity turned by theta, g = standard_gravity (sin theta, -cos theta).
class SquareOnSupport {
 public:
  explicit SquareOnSupport(Target support) {
    w.shapes.push_back(sphero_shape(4));
    const HostShape& s = w.shapes[0];
    const double below = depth_below(s, 0.0);
    w.gravity = {0.0, -kG};
    // the slider starts uphill of the support's centre, so it can slide 1.6 mm on the face
    const double x0 = -0.8e-3;
    if (support == Target::wall) {
      w.walls.push_back(Wall{{-0.01, 0.0}, {0.01, 0.0}, kMu, true});
    } else {
      add_host(w, 0, {0.0, -below}, 0.0, 0);
      w.hosts.inv_mass[0] = 0.0;
      w.hosts.inv_inertia[0] = 0.0;
    }
    add_host(w, 0, {x0, below - s.mass * kG / (2.0 * kK)}, 0.0, 0);
    slider = w.hosts.size() - 1;
    const double zeta = damping_ratio_for_restitution(0.5);
    configure(s_, zeta, kMu, contact_time(kK, s.mass, zeta) / 100.0);
    for (Wall& wl : w.walls) wl.friction = kMu;
    prepare(w, s_);
  }

  template <class F>
  void run(double duration, double theta0, double theta1, F&& each_step) {
    const int steps = static_cast<int>(std::lround(duration / s_.dt));
    for (int k = 1; k <= steps; ++k) {
      const double th = theta0 + (theta1 - theta0) * k / steps;
      w.gravity = {kG * std::sin(th), -kG * std::cos(th)};
      step(w, s_);
      each_step();
    }
  }
  void run(double duration, double theta0, double theta1) { run(duration, theta0, theta1, [] {}); }

  static constexpr double kMu = 0.5;
  SingleThread one;
  World w;
  Stepper s_;
  size_t slider = 0;
};

double deg(double d) { return d * pi / 180.0; }

void expect_sticks(Target support) {
  SquareOnSupport sq(support);
  sq.run(0.02, 0.0, 0.0);
  const double theta = std::atan(SquareOnSupport::kMu) - deg(1.0);
  sq.run(0.05, 0.0, theta);
  const size_t i = sq.slider;
  const double x0 = sq.w.hosts.x[i], y0 = sq.w.hosts.y[i];
  double max_disp = 0.0, max_angle = 0.0;
  sq.run(0.3, theta, theta, [&] {
    const Hosts& h = sq.w.hosts;
    max_disp = std::max(max_disp, std::hypot(h.x[i] - x0, h.y[i] - y0));
    max_angle = std::max(max_angle, std::abs(h.angle[i]));
  });
  std::printf("  %s, theta = %.2f deg: displacement over 0.3 s at most %.3g m (%.3g d_eq), angle %.3g rad\n",
              support == Target::wall ? "wall" : "fixed square", theta * 180 / pi, max_disp, max_disp / kDeq,
              max_angle);
  // The springs' elastic deflection is M g sin theta / (2 k_t) ~ 1e-7 m; a lost spring
  // (a contact re-keyed) or a viscous law would creep by more than 1e-2 d_eq in 0.3 s.
  EXPECT_LT(max_disp, 1e-4 * kDeq);
  EXPECT_LT(max_angle, 1e-4);
}

void expect_slides(Target support) {
  SquareOnSupport sq(support);
  sq.run(0.02, 0.0, 0.0);
  const double mu = SquareOnSupport::kMu;
  const double theta = std::atan(mu) + deg(1.0);
  sq.run(0.02, 0.0, theta);
  sq.run(0.01, theta, theta);
  const size_t i = sq.slider;
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  const double t0 = sq.w.time;
  sq.run(0.08, theta, theta, [&] {
    const double t = sq.w.time - t0, v = sq.w.hosts.vx[i];
    st += t, sv += v, stt += t * t, stv += t * v;
    ++n;
  });
  const double a = (n * stv - st * sv) / (n * stt - st * st);
  const double want = kG * (std::sin(theta) - mu * std::cos(theta));
  std::printf("  %s, theta = %.2f deg: a = %.5g m/s^2 vs g (sin - mu cos) = %.5g (%.3f %%), at x = %.3g m\n",
              support == Target::wall ? "wall" : "fixed square", theta * 180 / pi, a, want, 100 * (a / want - 1),
              sq.w.hosts.x[i]);
  EXPECT_NEAR(a, want, 0.01 * want);
}

TEST(SpheropolygonFriction, SquareSticksOnFixedSquareBelowFrictionAngle) { expect_sticks(Target::free_copy); }
TEST(SpheropolygonFriction, SquareSlidesOnFixedSquareAboveFrictionAngle) { expect_slides(Target::free_copy); }
TEST(SpheropolygonFriction, SquareSticksOnWallBelowFrictionAngle) { expect_sticks(Target::wall); }
TEST(SpheropolygonFriction, SquareSlidesOnWallAboveFrictionAngle) { expect_slides(Target::wall); }

}  // namespace
}  // namespace sipdem

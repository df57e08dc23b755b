// Concave hosts through the whole stepper (eq. 1-6, rigid covers): a cross stands at rest
// on the end of an arm; and two crosses interlocked, an arm of each in the other's
// re-entrant corner, hold a frictionless load that only the corner's faces can carry.
// Gravity is turned by theta instead of tilting the floor (docs/validation.md). (A 3:1
// rod on an incline: test_friction.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "paper_grain.hpp"
#include "single_thread.hpp"
#include "sipdem/integrate/stepper.hpp"
#include "sipdem/integrate/time_step.hpp"
#include "sipdem/physics/restitution.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double kG = standard_gravity;
using grain::kArea;
using grain::kDs;
using grain::kK;
const double kDeq = std::sqrt(4.0 * kArea / pi);

// The plus of two 3 x 1 bars (area 5 units), one unit u = sqrt(A / 5) long.
const double kUnit = std::sqrt(kArea / 5.0);
ShapeDef cross_shape() {
  return make_outline_shape({{0.5, -1.5}, {0.5, -0.5}, {1.5, -0.5}, {1.5, 0.5}, {0.5, 0.5}, {0.5, 1.5},
                             {-0.5, 1.5}, {-0.5, 0.5}, {-1.5, 0.5}, {-1.5, -0.5}, {-0.5, -0.5}, {-0.5, -1.5}},
                            kArea);
}

// One shape's world with a long floor wall at y = 0; hosts are added by the test.
struct Scene {
  Scene(const ShapeDef& shape, double mu) {
    const HostShape hs = grain::host_shape(shape);
    w.shapes.push_back(hs);
    w.walls.push_back(Wall{{-0.05, 0.0}, {0.10, 0.0}, mu, true});
    const double zeta = damping_ratio_for_restitution(0.5);
    s.model = Model::rigid;
    s.dt = time_step_limits({hs.mass, hs.inertia, hs.decoration.max_reach, hs.decoration.per_side, kK, zeta}).dt;
    s.contact = {kK, kK, zeta, zeta, mu};
    s.neighbor.skin = 1e-4;
    s.neighbor.lo = {-0.06, -0.01};
    s.neighbor.hi = {0.11, 0.03};
  }
  const HostShape& shape() const { return w.shapes[0]; }

  // Runs `duration` s with gravity turned from theta0 to theta1 (from -y towards +x).
  template <class F>
  void run(double duration, double theta0, double theta1, F&& each_step) {
    const int steps = static_cast<int>(std::lround(duration / s.dt));
    for (int k = 1; k <= steps; ++k) {
      const double th = theta0 + (theta1 - theta0) * k / steps;
      w.gravity = {kG * std::sin(th), -kG * std::cos(th)};
      step(w, s);
      each_step();
    }
  }
  void run(double duration, double theta0, double theta1) { run(duration, theta0, theta1, [] {}); }

  SingleThread one;
  World w;
  Stepper s;
};

double deg(double d) { return d * pi / 180.0; }

TEST(OutlineStability, CrossStandsAtRestOnAnArmAndUnderATiltBelowFriction) {
  constexpr double mu = 0.5;
  Scene sc(cross_shape(), mu);
  const int face = static_cast<int>(std::ceil(kUnit / kDs - 1e-12)) + 1;  // sub-spheres on an arm's end
  add_host(sc.w, 0, {0.0, 1.5 * kUnit + 0.5 * kDs - sc.shape().mass * kG / (face * kK)}, 0.0, 0);
  prepare(sc.w, sc.s);
  sc.run(0.05, 0.0, 0.0);
  EXPECT_EQ(sc.s.contacts.wall_contacts, face);
  // A 5 deg tilt: below atan(mu) = 26.6 deg and below the tip about the arm's edge, atan(1/3) = 18.4 deg.
  const double theta = deg(5.0);
  sc.run(0.05, 0.0, theta);
  const double x0 = sc.w.hosts.x[0], y0 = sc.w.hosts.y[0];
  sc.run(0.3, theta, theta);
  const Hosts& h = sc.w.hosts;
  const double drift = std::hypot(h.x[0] - x0, h.y[0] - y0), angle = std::abs(h.angle[0]);
  const double speed = std::hypot(h.vx[0], h.vy[0]);
  std::printf("  cross on an arm, tilt 5 deg, after 0.3 s: drift %.3g m, angle %.3g rad, speed %.3g m/s\n", drift,
              angle, speed);
  EXPECT_LT(drift, 1e-4 * kDeq);
  EXPECT_LT(angle, 1e-3);
  EXPECT_LT(speed, 1e-4);
  EXPECT_EQ(sc.s.contacts.wall_contacts, face) << "still standing on the whole end face";
}

// Cross A fixed at the origin; cross B with its down arm in A's upper-right re-entrant
// corner (resting on A's right arm, its left face against A's up arm) and its left arm on
// the top of A's up arm: A's up arm tip sits in B's lower-left corner. Every face pair
// starts d_s apart (the sub-spheres just touching).
struct InterlockedCrosses : Scene {
  explicit InterlockedCrosses(double shift_x) : Scene(cross_shape(), 0.0) {
    w.walls.clear();
    add_host(w, 0, {0.0, 0.0}, 0.0, 0);
    w.hosts.inv_mass[0] = 0.0;
    w.hosts.inv_inertia[0] = 0.0;
    add_host(w, 0, {kUnit + kDs + shift_x, 2.0 * kUnit + kDs}, 0.0, 0);
    prepare(w, s);
  }
};

TEST(OutlineInterlock, TwoCrossesCarryAFrictionlessLoadThroughTheReentrantCorner) {
  // Frictionless, loaded along (-1, -1)/sqrt 2: only the normal forces of the faces at A's
  // re-entrant corner (its up arm's side, -x) and of the faces B rests on (-y) can hold B.
  InterlockedCrosses ic(0.0);
  const double th = -deg(45.0);  // g along (-1, -1) / sqrt 2
  const double x0 = ic.w.hosts.x[1], y0 = ic.w.hosts.y[1];
  double max_overlap = 0.0;
  ic.run(0.1, th, th, [&] { max_overlap = std::max(max_overlap, ic.s.contacts.max_overlap); });
  double max_speed = 0.0, max_angle = 0.0;
  const double x1 = ic.w.hosts.x[1], y1 = ic.w.hosts.y[1];
  int64_t pairs = 0;
  ic.run(0.2, th, th, [&] {
    const Hosts& h = ic.w.hosts;
    max_speed = std::max(max_speed, std::hypot(h.vx[1], h.vy[1]));
    max_angle = std::max(max_angle, std::abs(h.angle[1]));
    max_overlap = std::max(max_overlap, ic.s.contacts.max_overlap);
    pairs = ic.s.contacts.contacts;
  });
  const double dx = ic.w.hosts.x[1] - x0, dy = ic.w.hosts.y[1] - y0;
  std::printf("  interlocked crosses: B moved (%.3g, %.3g) d_s, then %.3g d_s; speed %.3g m/s, angle %.3g rad, "
              "%lld touching pairs, overlap %.3g d_s\n",
              dx / kDs, dy / kDs, std::hypot(ic.w.hosts.x[1] - x1, ic.w.hosts.y[1] - y1) / kDs, max_speed, max_angle,
              static_cast<long long>(pairs), max_overlap / kDs);
  // At rest, pressed into the corner by the small overlaps of its springs.
  EXPECT_LT(max_speed, 1e-4);
  EXPECT_LT(max_angle, 1e-3);
  EXPECT_LT(dx, 0.0);
  EXPECT_LT(dy, 0.0);
  EXPECT_LT(std::hypot(dx, dy), 0.1 * kDs);
  EXPECT_LT(max_overlap, 0.1 * kDs);
  // Three faces carry it: more pairs than the one face that a -y load alone would use.
  EXPECT_GT(pairs, 2 * static_cast<int64_t>(std::ceil(kUnit / kDs)));

  // The forces on B pair by pair, frictionless and at rest: k_c overlap along the line of
  // centres. They balance the load, and the x part, which only normals can carry here,
  // goes mostly through the left face of B's down arm against the side of A's re-entrant
  // corner (the flat faces' sub-sphere pairs, offset along the face, add a little).
  sync_subspheres(ic.w, ic.s);
  const SubSpheres& b = ic.w.subs;
  Vec2 total, corner;
  for (size_t i = 0; i < b.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      if (b.host[i] == b.host[j] || ic.w.hosts.inv_mass[static_cast<size_t>(b.host[j])] == 0.0) continue;
      const Vec2 d{b.x[j] - b.x[i], b.y[j] - b.y[i]};
      const double dist = norm(d), overlap = b.radius[i] + b.radius[j] - dist;
      if (overlap <= 0.0) continue;
      const Vec2 f = d * (kK * overlap / dist);  // on j, B's sub-sphere
      total += f;
      if (std::abs(b.ox[j] + 0.5 * kUnit) < 1e-9 && b.oy[j] < -0.5 * kUnit - 1e-9) corner += f;
    }
  const double load = ic.shape().mass * kG / std::sqrt(2.0);
  std::printf("  contact force on B (%.4g, %.4g) x M g / sqrt 2; through the corner's side face (%.4g, %.4g)\n",
              total.x / load, total.y / load, corner.x / load, corner.y / load);
  EXPECT_NEAR(total.x, load, 1e-3 * load);
  EXPECT_NEAR(total.y, load, 1e-3 * load);
  EXPECT_GT(corner.x, 0.5 * load);
}

}  // namespace
}  // namespace sipdem

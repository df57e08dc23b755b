// Friction validation (paper eq. 1-3: Cundall-Strack tangential spring with the Coulomb cap
// |F_t| <= mu F_n), through the whole stepper (eq. 5-6 for the host, velocity Verlet).
//
// A square host (n = 4, A = 6.5 mm^2, d_s = 0.36 mm on the border: 9 sub-spheres per side),
// and a 3:1 rectangular rod on its long side, rests on a long horizontal floor wall. Instead of tilting the floor, gravity is turned by
// theta, g = standard_gravity (sin theta, -cos theta): the block-on-incline problem (docs/validation.md).
// With wall friction mu = 0.4 (atan mu = 21.8 deg, well below the square's tipping angle
// of 40.7 deg):
//  - below atan(mu) the tangential springs must hold the square at rest, with no creep (a
//    purely viscous tangential law would creep; so would friction computed from free
//    sub-sphere spins, which act as ball bearings);
//  - above atan(mu) it must slide with a = g (sin theta - mu cos theta).
// And a square launched along a level floor stops after v0^2 / (2 mu g).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <omp.h>

#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/integrate/stepper.hpp"
#include "sipdem/integrate/time_step.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/physics/restitution.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
using grain::kArea;
using grain::kDs;
using grain::kK;
using grain::host_shape;
constexpr double kG = standard_gravity;
constexpr double kMu = 0.4;  // wall friction
const double kDeq = std::sqrt(4.0 * kArea / pi);

double deg(double d) { return d * pi / 180.0; }

// One square on a floor; few sub-spheres, so an OpenMP fork/join per stage costs more than
// the work: run on one thread (results do not depend on the thread count).
class SquareOnFloor {
 public:
  explicit SquareOnFloor(double wall_mu, const ShapeDef& square = {4, kArea}) : saved_threads_(omp_get_max_threads()) {
    omp_set_num_threads(1);
    const HostShape hs = host_shape(square);
    per_side = hs.decoration.per_side;
    mass = hs.mass;
    w.shapes.push_back(hs);
    w.gravity = {0.0, -kG};
    w.walls.push_back(Wall{{-0.05, 0.0}, {0.10, 0.0}, wall_mu, true});
    // Resting on its bottom face (angle 0 puts a side flat at the bottom, a rectangle's long
    // one, whose line is the nearest to the centroid): the centres of the
    // bottom sub-spheres sit at -apothem, so they touch the floor with the static overlap
    // M g / (per_side k) of the per_side springs in parallel.
    const double apothem = shape_properties(square).inradius;
    const double rs = 0.5 * kDs;
    add_host(w, 0, {0.0, apothem + rs - mass * kG / (per_side * kK)}, 0.0, 0);

    const double zeta = damping_ratio_for_restitution(0.5);
    const TimeStepLimits lim =
        time_step_limits({hs.mass, hs.inertia, hs.decoration.max_reach, per_side, kK, zeta});
    s.model = Model::rigid;
    s.dt = lim.dt;
    s.contact = {kK, kK, zeta, zeta, 0.5};
    s.neighbor.skin = 1e-4;
    s.neighbor.lo = {-0.06, -0.01};
    s.neighbor.hi = {0.11, 0.02};
    prepare(w, s);
  }
  ~SquareOnFloor() { omp_set_num_threads(saved_threads_); }
  SquareOnFloor(const SquareOnFloor&) = delete;
  SquareOnFloor& operator=(const SquareOnFloor&) = delete;

  void set_tilt(double theta) { w.gravity = {kG * std::sin(theta), -kG * std::cos(theta)}; }

  // Runs for `duration` seconds; gravity turns linearly from theta0 to theta1 meanwhile.
  template <class F>
  void run(double duration, double theta0, double theta1, F&& each_step) {
    const int steps = static_cast<int>(std::lround(duration / s.dt));
    for (int k = 1; k <= steps; ++k) {
      set_tilt(theta0 + (theta1 - theta0) * k / steps);
      step(w, s);
      each_step();
    }
  }
  void run(double duration, double theta0, double theta1) {
    run(duration, theta0, theta1, [] {});
  }

  World w;
  Stepper s;
  int per_side = 0;
  double mass = 0.0;

 private:
  int saved_threads_;
};

TEST(FrictionIncline, SquareSticksBelowFrictionAngle) {
  // theta = atan(mu) - 1 deg = 20.8 deg: the weight's tangential part M g sin theta is
  // 95 % of the Coulomb bound mu M g cos theta, so the tangential springs must hold it.
  // Also a 3:1 rod on its long side (a face of 14 sub-spheres), which tips only at 71.6 deg.
  for (const ShapeDef& shape : {ShapeDef{4, kArea}, make_rectangle_shape(3.0, kArea)}) {
  SCOPED_TRACE(shape.outline.empty() ? "square" : "3:1 rod");
  SquareOnFloor sq(kMu, shape);
  EXPECT_EQ(sq.per_side, shape.outline.empty() ? 9 : 14);
  sq.run(0.02, 0.0, 0.0);  // settle on the level floor
  EXPECT_EQ(sq.s.contacts.wall_contacts, sq.per_side);
  const double x0 = sq.w.hosts.x[0], y0 = sq.w.hosts.y[0];
  const double theta = std::atan(kMu) - deg(1.0);
  // Tilt slowly (over 0.05 s, 500 times the contact period): a sudden tilt would add a
  // dynamic overshoot of the tangential load, and the test is about static friction.
  sq.run(0.05, 0.0, theta);
  const double x_tilted = sq.w.hosts.x[0];
  double max_disp = 0.0, max_angle = 0.0, max_speed = 0.0;
  sq.run(0.3, theta, theta, [&] {
    const Hosts& h = sq.w.hosts;
    max_disp = std::max(max_disp, std::hypot(h.x[0] - x0, h.y[0] - y0));
    max_angle = std::max(max_angle, std::abs(h.angle[0]));
    max_speed = std::max(max_speed, std::hypot(h.vx[0], h.vy[0]));
  });
  const double creep = std::abs(sq.w.hosts.x[0] - x_tilted);
  std::printf("  theta = %.2f deg: max displacement %.3g m (%.3g d_eq), creep over 0.3 s %.3g m, "
              "max angle %.3g rad, max speed %.3g m/s, dt = %.3g s\n",
              theta * 180.0 / pi, max_disp, max_disp / kDeq, creep, max_angle, max_speed, sq.s.dt);
  // The elastic deflection of the springs is M g sin theta / (per_side k_t) ~ 1e-8 m; a
  // viscous tangential law would creep at M g sin theta / (per_side eta) ~ 1e-4 m/s, i.e.
  // ~3e-5 m = 1e-2 d_eq over the 0.3 s hold.
  EXPECT_LT(max_disp, 1e-3 * kDeq);
  EXPECT_LT(creep, 1e-4 * kDeq);
  EXPECT_LT(max_angle, 1e-3);  // neither tipping nor rocking
  }
}

TEST(FrictionIncline, SquareSlidesAboveFrictionAngleWithCoulombAcceleration) {
  // theta = atan(mu) + 1 deg = 22.8 deg: the square must slide down the "incline" with
  // a = g (sin theta - mu cos theta) = 0.184 m/s^2 (Coulomb, eq. 3, on all contacts).
  for (const ShapeDef& shape : {ShapeDef{4, kArea}, make_rectangle_shape(3.0, kArea)}) {
  SCOPED_TRACE(shape.outline.empty() ? "square" : "3:1 rod");
  SquareOnFloor sq(kMu, shape);
  sq.run(0.02, 0.0, 0.0);
  const double theta = std::atan(kMu) + deg(1.0);
  sq.run(0.05, 0.0, theta);
  // Least-squares slope of the velocity along the floor over the hold, after 0.02 s for
  // the ramp's transient to die out.
  sq.run(0.02, theta, theta);
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  double max_angle = 0.0;
  const double t0 = sq.w.time;
  sq.run(0.25, theta, theta, [&] {
    const double t = sq.w.time - t0, v = sq.w.hosts.vx[0];
    st += t, sv += v, stt += t * t, stv += t * v;
    ++n;
    max_angle = std::max(max_angle, std::abs(sq.w.hosts.angle[0]));
  });
  const double a = (n * stv - st * sv) / (n * stt - st * st);
  const double want = kG * (std::sin(theta) - kMu * std::cos(theta));
  std::printf("  theta = %.2f deg: a = %.5g m/s^2 vs g(sin - mu cos) = %.5g (%.3f %%), slid %.3g m, "
              "max angle %.3g rad\n",
              theta * 180.0 / pi, a, want, 100.0 * (a / want - 1.0), sq.w.hosts.x[0], max_angle);
  // The acceleration is a small difference of two nearly equal forces (0.39 g - 0.37 g):
  // 1 % of a is 0.05 % of the friction force.
  EXPECT_NEAR(a, want, 0.01 * want);
  EXPECT_LT(max_angle, 1e-3);  // it slides, it does not tip
  }
}

TEST(FrictionSliding, SquareLaunchedOnLevelFloorStopsAtCoulombDistance) {
  // A square sliding on its face at v0 = 0.3 m/s with mu = 0.5 decelerates at mu g and
  // stops after v0^2 / (2 mu g) = 9.17 mm (docs/validation.md), then stays at rest (the spring
  // takes over from the dashpot-free slip without a rebound).
  const double mu = 0.5, v0 = 0.3;
  SquareOnFloor sq(mu);
  sq.run(0.02, 0.0, 0.0);
  const double x0 = sq.w.hosts.x[0];
  sq.w.hosts.vx[0] = v0;
  double t_stop = -1.0;
  const double t0 = sq.w.time;
  sq.run(0.1, 0.0, 0.0, [&] {
    if (t_stop < 0.0 && sq.w.hosts.vx[0] <= 0.0) t_stop = sq.w.time - t0;
  });
  const double dist = sq.w.hosts.x[0] - x0;
  const double want = v0 * v0 / (2.0 * mu * kG), want_t = v0 / (mu * kG);
  std::printf("  slide: distance %.5g m vs %.5g m (%.3f %%), stop time %.5g s vs %.5g s, final speed %.3g m/s\n",
              dist, want, 100.0 * (dist / want - 1.0), t_stop, want_t, std::abs(sq.w.hosts.vx[0]));
  EXPECT_NEAR(dist, want, 0.01 * want);
  EXPECT_NEAR(t_stop, want_t, 0.01 * want_t);
  EXPECT_LT(std::abs(sq.w.hosts.vx[0]), 1e-4 * v0);
}

}  // namespace
}  // namespace sipdem

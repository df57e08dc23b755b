// Contact-law validation (paper eq. 1-3) and its calibration (restitution.hpp).
//
// 1. contact_force as a pure function: no tensile normal force, the Coulomb cap
//    |F_t| <= mu F_n of eq. 3 and the slip rule of the Cundall-Strack spring.
// 2. The calibration: restitution_for_damping_ratio inverts damping_ratio_for_restitution,
//    and the no-tension closed forms (force zero at t_c) hold.
// 3. Head-on collisions run through the whole stepper (broad phase, eq. 1-3, the sums of
//    eq. 5-6, velocity Verlet): the realised restitution and contact duration match the
//    closed forms of the no-tension law for the pair's effective mass (m_eff = M/2 for two
//    equal hosts, M for a host on a wall), and with e = 1 kinetic energy is conserved.
//    Circles are used because each is one sub-sphere, so exactly one pair touches
//    (docs/validation.md: two pairs would double k and eta).
// 4. Elastic bounces under gravity (eta = 0, mu = 0) conserve the mechanical energy
//    (docs/validation.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>


#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/integrate/stepper.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/physics/contact_law.hpp"
#include "sipdem/physics/restitution.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"
#include "single_thread.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
using grain::kArea;
using grain::kDensity;
using grain::kThickness;
using grain::kK;
using grain::host_shape;


// --- 1. the pure contact function --------------------------------------------------------

TEST(ContactLaw, NormalForceIsSpringDashpotWithoutTension) {
  const ContactCoefficients c{kK, kK, 0.1, 0.1, 0.5};
  const Vec2 n{0.6, 0.8};  // unit normal from the partner to this side
  double xi = 0.0;
  // Approaching (v_n < 0): F_n = k delta - eta v_n > k delta, along +n.
  ContactForce f = contact_force(c, n, 1e-5, n * -0.2, 1e-6, xi);
  EXPECT_DOUBLE_EQ(f.normal, kK * 1e-5 + 0.1 * 0.2);
  EXPECT_NEAR(f.force.x, f.normal * n.x, 1e-15);
  EXPECT_NEAR(f.force.y, f.normal * n.y, 1e-15);
  EXPECT_NEAR(f.tangential, 0.0, 1e-15);  // v_rel is along n (to round-off)
  EXPECT_NEAR(xi, 0.0, 1e-20);
  // Separating fast enough that k delta - eta v_n < 0: the dashpot may not pull (no
  // tension, eq. 1), F_n = 0 exactly, and with it the Coulomb bound: no force at all and
  // the tangential spring is released.
  xi = 3e-7;
  f = contact_force(c, n, 1e-5, n * 0.5 + perp(n) * 0.01, 1e-6, xi);
  EXPECT_EQ(f.normal, 0.0);
  EXPECT_EQ(f.tangential, 0.0);
  EXPECT_EQ(f.force.x, 0.0);
  EXPECT_EQ(f.force.y, 0.0);
  EXPECT_EQ(xi, 0.0);
  // Just below the clip: separating at v_n = k delta / eta (1 - 1e-6) leaves a small
  // positive force, continuous through the clip.
  xi = 0.0;
  f = contact_force(c, n, 1e-5, n * (kK * 1e-5 / 0.1 * (1.0 - 1e-6)), 1e-6, xi);
  EXPECT_GT(f.normal, 0.0);
  EXPECT_NEAR(f.normal, kK * 1e-5 * 1e-6, 1e-15);
}

TEST(ContactLaw, TangentialSpringSticksThenCoulombCapsAndResetsHistory) {
  const double mu = 0.5, eta_t = 0.05, dt = 1e-6;
  const ContactCoefficients c{kK, kK, 0.0, eta_t, mu};
  const Vec2 n{0.0, 1.0};
  const Vec2 t = perp(n);  // (-1, 0)
  const double delta = 2e-5;  // F_n = k delta = 0.05 N, bound mu F_n = 0.025 N
  const double f_max = mu * kK * delta;

  // Stick: xi accumulates v_t dt, F_t = -k_t xi - eta_t v_t (eq. 1), below the bound.
  double xi = 0.0;
  const double v_t = 1e-3;
  ContactForce f = contact_force(c, n, delta, t * v_t, dt, xi);
  EXPECT_DOUBLE_EQ(xi, v_t * dt);
  EXPECT_DOUBLE_EQ(f.tangential, -kK * v_t * dt - eta_t * v_t);
  EXPECT_LT(std::abs(f.tangential), f_max);
  EXPECT_NEAR(f.force.x, f.tangential * t.x, 1e-18);  // F = n F_n + t F_t
  EXPECT_NEAR(f.force.y, f.normal, 1e-18);

  // Drive the spring far past the bound: |F_t| = mu F_n exactly (eq. 3), opposing the
  // slip, and the spring is reset to carry exactly the sliding force, xi = -F_t / k_t.
  for (int k = 0; k < 200; ++k) {
    f = contact_force(c, n, delta, t * 0.2, dt, xi);
    EXPECT_LE(std::abs(f.tangential), f_max * (1.0 + 1e-15));
    EXPECT_LE(std::abs(xi), f_max / kK * (1.0 + 1e-15));
  }
  EXPECT_DOUBLE_EQ(f.tangential, -f_max);
  EXPECT_DOUBLE_EQ(xi, -f.tangential / kK);
  EXPECT_DOUBLE_EQ(xi, mu * delta);

  // Reversal from slip: the spring unloads from the bound (xi decreases by v_t dt), so the
  // force changes continuously and does not jump to the opposite bound.
  const double xi_before = xi;
  f = contact_force(c, n, delta, t * -1e-4, dt, xi);
  EXPECT_DOUBLE_EQ(xi, xi_before - 1e-4 * dt);
  EXPECT_DOUBLE_EQ(f.tangential, -kK * xi + eta_t * 1e-4);
  EXPECT_LT(f.tangential, 0.0);
  EXPECT_LT(std::abs(f.tangential), f_max);

  // Reverse slip: the cap holds on the other side too.
  for (int k = 0; k < 400; ++k) f = contact_force(c, n, delta, t * -0.2, dt, xi);
  EXPECT_DOUBLE_EQ(f.tangential, f_max);
  EXPECT_DOUBLE_EQ(xi, -f_max / kK);

  // mu = 0: no tangential force at all, and no stored spring.
  const ContactCoefficients smooth{kK, kK, 0.0, eta_t, 0.0};
  xi = 0.0;
  f = contact_force(smooth, n, delta, t * 0.3, dt, xi);
  EXPECT_EQ(f.tangential, 0.0);
  EXPECT_EQ(xi, 0.0);
}

// --- 2. calibration ------------------------------------------------------------------------

TEST(ContactCalibration, RestitutionRoundTrip) {
  for (double e = 0.05; e < 0.999; e += 0.05)
    EXPECT_NEAR(restitution_for_damping_ratio(damping_ratio_for_restitution(e)), e, 1e-10) << "e = " << e;
  for (double e : {0.001, 0.01, 0.1, 0.13, 0.3, 0.5, 0.8, 0.99})
    EXPECT_NEAR(restitution_for_damping_ratio(damping_ratio_for_restitution(e)), e, 1e-10) << "e = " << e;
  // e(zeta) falls monotonically through the critical damping zeta = 1, where e = exp(-2)
  // (restitution.hpp); below it the law is overdamped and still well defined.
  EXPECT_NEAR(restitution_for_damping_ratio(1.0), std::exp(-2.0), 1e-6);
  EXPECT_LT(damping_ratio_for_restitution(0.3), 1.0);
  EXPECT_GT(damping_ratio_for_restitution(0.1), 1.0);
  double prev = 1.0;
  for (double z = 0.05; z < 5.0; z += 0.05) {
    EXPECT_LT(restitution_for_damping_ratio(z), prev) << "zeta = " << z;
    prev = restitution_for_damping_ratio(z);
  }
  EXPECT_EQ(damping_ratio_for_restitution(1.0), 0.0);
  EXPECT_DOUBLE_EQ(restitution_for_damping_ratio(0.0), 1.0);
  // Undamped: t_c = pi / w0, half a period.
  const double m = 2.3e-5;
  EXPECT_NEAR(contact_time(kK, m, 0.0), pi / std::sqrt(kK / m), 1e-15);
}

TEST(ContactCalibration, NoTensionForceVanishesAtContactTime) {
  // Closed-form check of restitution.hpp independent of its phase formula. Under- and
  // overdamped (e < exp(-2)), the overlap of a unit-speed impact is
  // delta(t) = e^{-beta t} sin(w t)/w (or sinh(s t)/s, s = sqrt(beta^2 - w0^2)); the force
  // k delta + eta delta' must be zero at t_c, positive just before and negative (tension,
  // cut off) just after, and the rebound speed -delta'(t_c) must be e.
  const double m = 2.3375e-5;
  const double w0 = std::sqrt(kK / m);
  for (double e : {0.05, 0.1, 0.3, 0.5, 0.8}) {
    const double zeta = damping_ratio_for_restitution(e);
    const double beta = zeta * w0, eta = 2.0 * beta * m;
    const bool under = zeta < 1.0;
    const double w = w0 * std::sqrt(std::abs(1.0 - zeta * zeta));
    const double tc = contact_time(kK, m, zeta);
    auto delta = [&](double t) { return std::exp(-beta * t) * (under ? std::sin(w * t) : std::sinh(w * t)) / w; };
    auto rate = [&](double t) {
      return std::exp(-beta * t) * (under ? std::cos(w * t) - beta / w * std::sin(w * t)
                                          : std::cosh(w * t) - beta / w * std::sinh(w * t));
    };
    auto force = [&](double t) { return kK * delta(t) + eta * rate(t); };
    EXPECT_NEAR(force(tc) / eta, 0.0, 1e-9) << "e = " << e;  // relative to the initial force eta v0
    EXPECT_GT(force(0.999 * tc), 0.0) << "e = " << e;
    EXPECT_LT(force(1.001 * tc), 0.0) << "e = " << e;
    EXPECT_GT(delta(tc), 0.0);  // the overlap is still open when the force vanishes
    EXPECT_NEAR(-rate(tc), e, 1e-9) << "e = " << e;
    if (under) {  // the textbook pair (tension allowed) differs by more than 1 %
      EXPECT_GT(std::abs(std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta)) - e), 0.01 * e);
    }
  }
}

// --- 3. collisions through the stepper --------------------------------------------------

void configure(Stepper& s, double zeta, double mu, double dt) {
  s.model = Model::rigid;
  s.dt = dt;
  s.contact = {kK, kK, zeta, zeta, mu};
  s.neighbor.skin = 1e-4;
  s.neighbor.lo = {-0.01, -0.01};
  s.neighbor.hi = {0.01, 0.01};
}

struct Collision {
  double v_before = 0.0;  // relative normal speed before, m/s
  double v_after = 0.0;   // after
  double ke_before = 0.0, ke_after = 0.0;  // J
  double force_time = 0.0;  // time with F_n > 0, s
  double max_overlap = 0.0; // m
  int64_t max_pairs = 0;    // most sub-sphere pairs touching at once
  double px_drift = 0.0;    // |total momentum change| (disc-disc), kg m/s
};

double kinetic_energy(const World& w) {
  double ke = 0.0;
  for (size_t i = 0; i < w.hosts.size(); ++i)
    ke += 0.5 * w.hosts.mass[i] * (w.hosts.vx[i] * w.hosts.vx[i] + w.hosts.vy[i] * w.hosts.vy[i]) +
          0.5 / w.hosts.inv_inertia[i] * w.hosts.omega[i] * w.hosts.omega[i];
  return ke;
}

// A world without gravity holding the disc shape of the paper's area, with the contact
// time of restitution e for effective mass M_eff = mass_share x the disc's mass.
struct DiscScene {
  World w;
  double r = 0.0, M = 0.0;  // the disc's sub-sphere radius (its own radius), its mass
  double zeta = 0.0, tc = 0.0;
  double gap = 2e-5;  // m, the approach starts this far from contact
};
DiscScene disc_scene(double e, double mass_share) {
  DiscScene d;
  d.w.gravity = {0.0, 0.0};
  d.w.shapes.push_back(host_shape(ShapeDef{0, kArea}));
  d.r = d.w.shapes[0].decoration.subspheres[0].radius;
  d.M = d.w.shapes[0].mass;
  d.zeta = damping_ratio_for_restitution(e);
  d.tc = contact_time(kK, mass_share * d.M, d.zeta);
  return d;
}

// Steps through the approach at speed v and three contact times more, recording the
// touching count and overlap; `normal(st)` gives the step's touching count and the
// normal force on host 0 (no tension, eq. 1: it must never pull).
template <class Normal>
Collision collide(DiscScene& d, double dt_fraction, double v, Normal normal) {
  Stepper s;
  configure(s, d.zeta, 0.5, d.tc * dt_fraction);
  prepare(d.w, s);
  Collision c;
  c.v_before = v;  // the normal approach speed
  c.ke_before = kinetic_energy(d.w);
  const int steps = static_cast<int>((d.gap / v + 3.0 * d.tc) / s.dt);
  for (int k = 0; k < steps; ++k) {
    step(d.w, s);
    const auto [pairs, fn] = normal(s.contacts);
    c.max_pairs = std::max(c.max_pairs, pairs);
    c.max_overlap = std::max(c.max_overlap, s.contacts.max_overlap);
    EXPECT_GE(fn, 0.0);
    if (fn > 0.0) c.force_time += s.dt;
  }
  c.ke_after = kinetic_energy(d.w);
  return c;
}

// Two equal circles approach head-on along x at +-v/2 from a gap g0; runs until they
// have separated again.
Collision disc_disc(double e, double dt_fraction, double v = 0.1) {
  DiscScene d = disc_scene(e, 0.5);
  World& w = d.w;
  add_host(w, 0, {-d.r - 0.5 * d.gap, 0.0}, 0.0, 0);
  add_host(w, 0, {d.r + 0.5 * d.gap, 0.0}, 0.0, 0);
  w.hosts.vx[0] = 0.5 * v;
  w.hosts.vx[1] = -0.5 * v;
  const double p0 = d.M * (w.hosts.vx[0] + w.hosts.vx[1]);
  double px_drift = 0.0;
  Collision c = collide(d, dt_fraction, v, [&](const ContactStats& st) {
    px_drift = std::max(px_drift, std::abs(d.M * (w.hosts.vx[0] + w.hosts.vx[1]) - p0));
    // Normal force on host 0 from host 1 (eq. 5 with g = 0: the host force is the contact
    // force; n points from 1 to 0, i.e. -x, so F_n = -F_x).
    return std::pair{st.contacts, -w.hosts.fx[0]};
  });
  EXPECT_GT(w.hosts.x[1] - w.hosts.x[0], 2.0 * d.r) << "the discs must have separated";
  c.px_drift = px_drift;
  c.v_after = w.hosts.vx[1] - w.hosts.vx[0];
  return c;
}

// A circle falls (gravity off, so the approach speed is exactly v) onto a long horizontal
// wall segment at y = 0.
Collision disc_wall(double e, double dt_fraction, double v = 0.1) {
  DiscScene d = disc_scene(e, 1.0);  // m_eff = M against a wall
  World& w = d.w;
  w.walls.push_back(Wall{{-0.005, 0.0}, {0.005, 0.0}, 0.5, true});
  add_host(w, 0, {0.0, d.r + d.gap}, 0.0, 0);
  w.hosts.vy[0] = -v;
  Collision c = collide(d, dt_fraction, v, [&](const ContactStats& st) {
    return std::pair{st.wall_contacts, w.hosts.fy[0]};  // the wall's normal is +y; g = 0
  });
  EXPECT_GT(w.hosts.y[0], d.r) << "the disc must have left the wall";
  c.v_after = w.hosts.vy[0];
  return c;
}

// Time step for the collision runs. The dashpot force jumps from 0 to eta v0 when the
// overlap opens (eq. 1), and velocity Verlet samples that jump at the first step inside
// the contact, so the impulse carries an error of up to +-eta v0 dt / 2, i.e. an error in
// e of up to beta dt = zeta w0 dt, depending on where the onset falls between two steps.
// At dt = t_c/100 and e = 0.3 (zeta = 0.50, w0 t_c = 2.42) that bound is 0.012, 4 % of e
// (measured there: 0.4 %, a lucky phase); at t_c/1000 it is 0.4 %, inside the 1 %
// tolerance whatever the phase: a resolution choice, not a tolerance. The contact time is
// counted in whole steps, so it is resolved to dt = 0.1 % of t_c.
constexpr double kDtFraction = 1.0 / 1000.0;

// One collision against its closed forms: e = v_after / v_before and the contact time of
// eq. 1 for effective mass m_eff, with exactly one sub-sphere touching (`what` says which).
void expect_restitution_and_contact_time(const char* what, const Collision& c, double e, double m_eff) {
  const double tc = contact_time(kK, m_eff, damping_ratio_for_restitution(e));
  const double e_meas = c.v_after / c.v_before;
  std::printf("  %s e = %.2f: measured e = %.5f (%.3f %%), t_c = %.5g s vs %.5g s (%.3f %%), max overlap %.3g m\n",
              what, e, e_meas, 100.0 * (e_meas / e - 1.0), c.force_time, tc, 100.0 * (c.force_time / tc - 1.0),
              c.max_overlap);
  EXPECT_EQ(c.max_pairs, 1) << what << ": exactly one sub-sphere must touch";
  EXPECT_NEAR(e_meas, e, 0.01 * e) << what << ": restitution within 1 %";
  EXPECT_NEAR(c.force_time, tc, 0.02 * tc) << what << ": contact time within 2 %";
}

TEST(ContactCollision, DiscDiscRestitutionAndContactTime) {
  const SingleThread one_thread;
  const double M = kDensity * kArea * kThickness;
  for (double e : {0.3, 0.5, 0.8}) {
    const Collision c = disc_disc(e, kDtFraction);
    expect_restitution_and_contact_time("disc-disc", c, e, 0.5 * M);
    // Pairwise +-F: total momentum is conserved to round-off.
    EXPECT_LT(c.px_drift, 1e-12 * M * c.v_before);
  }
}

TEST(ContactCollision, DiscWallRestitutionAndContactTime) {
  const SingleThread one_thread;
  const double M = kDensity * kArea * kThickness;
  for (double e : {0.3, 0.5, 0.8}) expect_restitution_and_contact_time("disc-wall", disc_wall(e, kDtFraction), e, M);
}

TEST(ContactCollision, OverdampedRestitutionBelowExpMinus2) {
  const SingleThread one_thread;
  // e = 0.1 < exp(-2) needs zeta > 1 (restitution.hpp, overdamped branch). The onset error
  // of the dashpot jump (see kDtFraction) is about zeta w0 dt, which with zeta = 1.2 needs
  // t_c/5000 to stay well inside 1 % of e.
  const double M = kDensity * kArea * kThickness;
  const double e = 0.1, zeta = damping_ratio_for_restitution(e);
  ASSERT_GT(zeta, 1.0);
  const Collision dd = disc_disc(e, 1.0 / 5000.0);
  const Collision dw = disc_wall(e, 1.0 / 5000.0);
  const double tc_dd = contact_time(kK, 0.5 * M, zeta), tc_dw = contact_time(kK, M, zeta);
  std::printf("  e = 0.1 (zeta = %.4f): disc-disc e = %.5f, t_c %.5g vs %.5g s; disc-wall e = %.5f, t_c %.5g vs %.5g s\n",
              zeta, dd.v_after / dd.v_before, dd.force_time, tc_dd, dw.v_after / dw.v_before, dw.force_time, tc_dw);
  EXPECT_NEAR(dd.v_after / dd.v_before, e, 0.01 * e);
  EXPECT_NEAR(dw.v_after / dw.v_before, e, 0.01 * e);
  EXPECT_NEAR(dd.force_time, tc_dd, 0.02 * tc_dd);
  EXPECT_NEAR(dw.force_time, tc_dw, 0.02 * tc_dw);
}

TEST(ContactCollision, ElasticCollisionsConserveKineticEnergy) {
  const SingleThread one_thread;
  // e = 1 (zeta = 0): the normal force is a pure spring that starts and ends at zero
  // force, so no jump is sampled; at the coarser t_c/100 velocity Verlet already keeps
  // the kinetic energy after the collision within 0.1 % of that before.
  for (double frac : {1.0 / 100.0, kDtFraction}) {
    const Collision dd = disc_disc(1.0, frac);
    const Collision dw = disc_wall(1.0, frac);
    std::printf("  e = 1, dt = t_c/%.0f: KE ratio disc-disc %.7f, disc-wall %.7f\n", 1.0 / frac,
                dd.ke_after / dd.ke_before, dw.ke_after / dw.ke_before);
    EXPECT_NEAR(dd.ke_after / dd.ke_before, 1.0, 1e-3);
    EXPECT_NEAR(dw.ke_after / dw.ke_before, 1.0, 1e-3);
    EXPECT_EQ(dd.max_pairs, 1);
    EXPECT_EQ(dw.max_pairs, 1);
  }
}

// --- energy over many bounces --------------------------------------------------------

// Drops a host at rest from height h0 (its lowest point above the floor) with e = 1,
// mu = 0 and gravity on. At each apex (vy turning from up to down, out of contact) it
// records the height of the lowest point at angle 0 and the mechanical energy
// (E - E0) / (M g h0), with E = M g y + M |V|^2 / 2 + I Omega^2 / 2 (no spring is loaded).
struct Bounces {
  std::vector<double> apex;        // apex height / h0
  std::vector<double> energy;      // (E - E0) / (M g h0) at each apex
  double max_spin_energy = 0.0;    // largest I Omega^2 / 2 / (M g h0) seen at an apex
};

Bounces bounce(ShapeDef shape, double h0, double dt, int bounces) {
  World w;
  w.shapes.push_back(host_shape(shape));
  const HostShape& hs = w.shapes[0];
  double low = 0.0;  // depth of the lowest sub-sphere surface below the centroid at angle 0
  for (const SubSphere& m : hs.decoration.subspheres) low = std::max(low, -m.offset.y + m.radius);
  w.walls.push_back(Wall{{-0.02, 0.0}, {0.02, 0.0}, 0.0, true});
  add_host(w, 0, {0.0, low + h0}, 0.0, 0);
  Stepper s;
  s.model = Model::rigid;
  s.dt = dt;
  s.contact = {kK, kK, 0.0, 0.0, 0.0};
  s.neighbor.skin = 1e-4;
  s.neighbor.lo = {-0.02, -0.01};
  s.neighbor.hi = {0.02, 0.05};
  prepare(w, s);
  const double g = -w.gravity.y, M = hs.mass, I = hs.inertia;
  const double scale = M * g * h0;
  const double e0 = M * g * w.hosts.y[0];
  Bounces out;
  double prev_vy = w.hosts.vy[0];
  const double period = 2.0 * std::sqrt(2.0 * h0 / g);
  const int64_t max_steps = static_cast<int64_t>((bounces + 0.5) * period / dt);
  for (int64_t k = 0; k < max_steps && static_cast<int>(out.apex.size()) < bounces; ++k) {
    step(w, s);
    const Hosts& h = w.hosts;
    const double vy = h.vy[0];
    if (prev_vy > 0.0 && vy <= 0.0 && s.contacts.wall_contacts == 0) {
      // The parabola's top from the velocity zero crossing: y_top = y + vy^2 / 2g.
      out.apex.push_back((h.y[0] + vy * vy / (2.0 * g) - low) / h0);
      const double spin = 0.5 * I * h.omega[0] * h.omega[0];
      const double e = M * g * h.y[0] + 0.5 * M * (h.vx[0] * h.vx[0] + vy * vy) + spin;
      out.energy.push_back((e - e0) / scale);
      out.max_spin_energy = std::max(out.max_spin_energy, spin / scale);
    }
    prev_vy = vy;
  }
  return out;
}

TEST(ContactEnergy, ElasticBouncesConserveEnergy) {
  const SingleThread one_thread;
  // With eta = 0 and mu = 0 the only forces are gravity and the conservative springs of
  // eq. 1 (velocity Verlet on eq. 5-6), so the mechanical energy must come back after
  // every bounce (docs/validation.md: within 1 % of M g h0 over 20 bounces at dt = 1e-5 s).
  const double d_eq = std::sqrt(4.0 * kArea / pi);
  const double dt = 1e-5;

  // A circle (one sub-sphere) dropped 10 d_eq: no torque at all, so it must return to its
  // drop height itself, within 1 % of h0, at each of 20 bounces.
  {
    const Bounces b = bounce({0, kArea}, 10.0 * d_eq, dt, 20);
    ASSERT_EQ(b.apex.size(), 20u);
    double worst_h = 0.0, worst_e = 0.0;
    for (double a : b.apex) worst_h = std::max(worst_h, std::abs(a - 1.0));
    for (double e : b.energy) worst_e = std::max(worst_e, std::abs(e));
    std::printf("  circle, h0 = 10 d_eq: 20 bounces, worst apex error %.3g %% of h0, energy %.3g %%\n",
                100.0 * worst_h, 100.0 * worst_e);
    EXPECT_LT(worst_h, 0.01);
    EXPECT_LT(worst_e, 0.01);
  }

  // A hexagon dropped flat on a face from 2 d_eq: the six sub-spheres of the face touch at
  // once, a stiffer contact, w_face = sqrt(6 k / M) = 1.8e4 rad/s. The flat landing is
  // unstable: the round-off tilt grows by about 10^3 per bounce, and after a few bounces
  // the hexagon lands on corners and spins, so the apex height is not conserved (energy
  // goes into rotation) but the total energy must be, within 1 % of M g h0 at each of 10
  // bounces. Resolution: velocity Verlet samples each contact onset (a kink in the force)
  // with an energy error of order (w dt)^2 per impact; at dt = 1e-5 s (w_face dt = 0.18) a
  // one-degree-of-freedom spring of 6 k already loses or gains up to 0.7 % per impact, so
  // the hexagon runs at dt = 0.05 / w_face.
  {
    const double w_face = std::sqrt(6.0 * kK / (kDensity * kArea * kThickness));
    const Bounces b = bounce({6, kArea}, 2.0 * d_eq, 0.05 / w_face, 10);
    ASSERT_EQ(b.energy.size(), 10u);
    double worst_e = 0.0, lowest = 1.0;
    for (double e : b.energy) worst_e = std::max(worst_e, std::abs(e));
    for (double a : b.apex) lowest = std::min(lowest, a);
    std::printf("  hexagon, h0 = 2 d_eq, dt = %.3g s: 10 bounces, worst energy error %.3g %% of M g h0 "
                "(lowest apex %.3f h0, largest spin energy %.3f M g h0)\n",
                0.05 / w_face, 100.0 * worst_e, lowest, b.max_spin_energy);
    EXPECT_LT(worst_e, 0.01);
  }
}

}  // namespace
}  // namespace sipdem

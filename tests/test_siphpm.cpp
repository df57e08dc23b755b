// The SIPHPM model (paper eq. 4-8): sub-spheres as their own degrees of freedom held to
// the host border by damped restoring springs. Checks that it converges to the rigid
// clump as k_r grows, that the exact restoring integrator is stable where an explicit
// one is not, and what the restoring springs do to momentum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/integrate/time_step.hpp"
#include "sipdem/physics/restitution.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"

namespace sipdem {
namespace {

constexpr double d_s = grain::kDs, k_c = grain::kK;

HostShape hexagon() { return grain::host_shape({6, grain::kArea}); }

Stepper make_stepper(const World& w, Model model, double k_r_factor, RestoringIntegrator integrator, bool reaction,
                     double dt, Vec2 lo, Vec2 hi) {
  Stepper s;
  s.model = model;
  s.dt = dt;
  s.contact = {k_c, k_c, damping_ratio_for_restitution(0.5), damping_ratio_for_restitution(0.5), 0.5};
  const HostShape& hs = w.shapes[0];
  const double m_p = 0.05 * hs.mass / static_cast<double>(hs.decoration.subspheres.size());
  const double k_r = k_r_factor * k_c;
  s.siphpm.springs = {{m_p, k_r, 2.0 * std::sqrt(k_r * m_p)}};
  s.siphpm.k_c = k_c;
  s.siphpm.reaction = reaction;
  s.siphpm.integrator = integrator;
  s.neighbor.skin = d_s;
  s.neighbor.lo = lo;
  s.neighbor.hi = hi;
  return s;
}

// The convergence tests resolve the time integration ten times finer than the auto step:
// at the auto step the time-discretisation error of contact onsets (which sub-sphere
// touches first, a step earlier or later) is larger than the model error being measured
// once k_r exceeds about 30 k_c, and the comparison would measure the integrator rather
// than the model. The other tests run at the auto step.
constexpr double convergence_dt_fraction = 0.1;

double contact_dt(const HostShape& hs) {
  return time_step_limits({hs.mass, hs.inertia, hs.decoration.max_reach, hs.decoration.per_side, k_c,
                           damping_ratio_for_restitution(0.5)})
      .dt;
}

struct Pose {
  double x, y, angle;
};

// Prepares and steps the world, recording the pose of host 0 after every step.
std::vector<Pose> record_first_host(World& w, Stepper& s, int steps) {
  prepare(w, s);
  std::vector<Pose> out;
  for (int n = 0; n < steps; ++n) {
    step(w, s);
    out.push_back({w.hosts.x[0], w.hosts.y[0], w.hosts.angle[0]});
  }
  return out;
}

// A hexagon dropped from rest onto a floor (edge-first at angle 0, corner-first at 30
// degrees), recorded over the bounce.
std::vector<Pose> drop_on_floor(Model model, double k_r_factor, double angle, int steps) {
  World w;
  w.shapes.push_back(hexagon());
  w.walls.push_back({{-0.05, 0.0}, {0.05, 0.0}, 0.5, true});
  const double reach = w.shapes[0].decoration.max_reach;
  add_host(w, 0, {0.0, reach + 1e-5}, angle * M_PI / 180.0, 0);
  w.hosts.vy[0] = -0.2;  // arrives at 0.2 m/s
  w.hosts.omega[0] = 3.0;
  Stepper s = make_stepper(w, model, k_r_factor, RestoringIntegrator::exact, false,
                           convergence_dt_fraction * contact_dt(w.shapes[0]), {-0.05, -0.01}, {0.05, 0.05});
  return record_first_host(w, s, steps);
}

// Two hexagons colliding off-centre.
std::vector<Pose> hexagon_collision(Model model, double k_r_factor, int steps) {
  World w;
  w.shapes.push_back(hexagon());
  w.gravity = {0.0, 0.0};
  const double reach = w.shapes[0].decoration.max_reach;
  add_host(w, 0, {-reach - 2e-5, 0.0}, 0.0, 0);
  add_host(w, 0, {reach + 2e-5, 0.2 * reach}, 0.4, 0);
  w.hosts.vx[0] = 0.2;
  w.hosts.vx[1] = -0.2;
  Stepper s = make_stepper(w, model, k_r_factor, RestoringIntegrator::exact, false,
                           convergence_dt_fraction * contact_dt(w.shapes[0]), {-0.05, -0.05}, {0.05, 0.05});
  return record_first_host(w, s, steps);
}

// Largest distance between two host trajectories: position, plus angle times the
// circumradius (the displacement of a vertex), in units of d_s.
double trajectory_error(const std::vector<Pose>& a, const std::vector<Pose>& b, double radius) {
  double worst = 0.0;
  for (size_t n = 0; n < a.size(); ++n)
    worst = std::max(worst, (std::hypot(a[n].x - b[n].x, a[n].y - b[n].y) + radius * std::abs(a[n].angle - b[n].angle)) / d_s);
  return worst;
}

void expect_convergence(const char* what, const std::function<std::vector<Pose>(Model, double)>& run) {
  const std::vector<Pose> rigid = run(Model::rigid, 0.0);
  const double radius = shape_properties({6, grain::kArea}).circumradius;
  const std::vector<double> factors = {10.0, 30.0, 100.0, 300.0, 1000.0, 3000.0};
  std::vector<double> errors;
  for (double f : factors) errors.push_back(trajectory_error(run(Model::siphpm, f), rigid, radius));
  for (size_t k = 0; k < factors.size(); ++k) {
    std::printf("  %s: k_r = %5.0f k_c  max trajectory error %.3e d_s", what, factors[k], errors[k]);
    if (k > 0) std::printf("  observed order %.2f", std::log(errors[k - 1] / errors[k]) / std::log(factors[k] / factors[k - 1]));
    std::printf("\n");
  }
  for (size_t k = 1; k < errors.size(); ++k) EXPECT_LT(errors[k], errors[k - 1]) << what << " k_r factor " << factors[k];
  // The skin is a series spring of compliance 1/k_r: the error is first order in 1/k_r,
  // so over 2.5 decades of k_r it must fall by more than two decades.
  EXPECT_LT(errors.back(), 0.01 * errors.front()) << what;
  EXPECT_LT(errors.back(), 1e-3) << what << ": at 3000 k_c within 0.1 % of d_s of the rigid trajectory";
}

TEST(Siphpm, ConvergesToRigidForEdgeFirstDrop) {
  expect_convergence("edge-first drop", [](Model m, double f) { return drop_on_floor(m, f, 0.0, 4000); });  // 3.3 ms
}

TEST(Siphpm, ConvergesToRigidForCornerFirstDrop) {
  expect_convergence("corner-first drop", [](Model m, double f) { return drop_on_floor(m, f, 30.0, 4000); });
}

TEST(Siphpm, ConvergesToRigidForHexagonCollision) {
  expect_convergence("hexagon-hexagon", [](Model m, double f) { return hexagon_collision(m, f, 2000); });  // 1.6 ms
}

// A hexagon resting on a floor, with k_r chosen so that w_r dt = 4 (explicit update
// unstable beyond w_r dt = 2): the exact integrator stays bounded and pseudo-rigid, the
// explicit one diverges.
double resting_deviation(RestoringIntegrator integrator, double& k_r_factor_out) {
  World w;
  w.shapes.push_back(hexagon());
  w.walls.push_back({{-0.05, 0.0}, {0.05, 0.0}, 0.5, true});
  const HostShape& hs = w.shapes[0];
  const double dt = contact_dt(hs);
  const double m_p = 0.05 * hs.mass / static_cast<double>(hs.decoration.subspheres.size());
  const double w_r = 4.0 / dt;
  const double k_r_factor = w_r * w_r * m_p / k_c;
  k_r_factor_out = k_r_factor;
  add_host(w, 0, {0.0, hs.decoration.max_reach - 1e-6}, 0.0, 0);
  Stepper s = make_stepper(w, Model::siphpm, k_r_factor, integrator, false, dt, {-0.05, -0.01}, {0.05, 0.05});
  prepare(w, s);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    step(w, s);
    worst = std::max(worst, s.max_deviation);
    if (!std::isfinite(worst) || worst > 1.0) return INFINITY;
  }
  return worst;
}

TEST(Siphpm, ExactRestoringIntegratorIsStableWhereExplicitDiverges) {
  double f = 0.0;
  const double exact = resting_deviation(RestoringIntegrator::exact, f);
  const double explicit_ = resting_deviation(RestoringIntegrator::explicit_, f);
  std::printf("  k_r = %.0f k_c (w_r dt = 4): max |dzeta| exact %.3e d_s, explicit %s\n", f, exact / d_s,
              std::isfinite(explicit_) ? "bounded" : "diverged");
  EXPECT_LT(exact / d_s, 0.02);
  EXPECT_FALSE(std::isfinite(explicit_));
}

// A dozen hexagons dropped into a walled box, where sub-spheres come into and go out of
// contact all the time. Stepping only the sub-spheres a contact force has reached lately,
// with all others on their host's free response (superposition), must give what
// stepping every sub-sphere by its whole deviation gives, to round-off: hosts and every
// deviation, over the whole pile-up.
TEST(Siphpm, FreeResponseGivesWhatSteppingEverySubSphereGives) {
  auto pile = [](bool step_all, World& w) {
    w.shapes.push_back(hexagon());
    const double reach = w.shapes[0].decoration.max_reach, half = 3.2 * reach;
    w.walls.push_back({{-half, 0.0}, {half, 0.0}, 0.5, true});
    w.walls.push_back({{-half, 0.0}, {-half, 0.1}, 0.5, true});
    w.walls.push_back({{half, 0.0}, {half, 0.1}, 0.5, true});
    for (int k = 0; k < 12; ++k)
      add_host(w, 0, {((k % 3) - 1) * 2.1 * reach + 0.1 * reach * (k % 2), (1.2 + 2.2 * (k / 3)) * reach}, 0.3 * k, 0);
    Stepper s = make_stepper(w, Model::siphpm, 10.0, RestoringIntegrator::exact, false, contact_dt(w.shapes[0]),
                             {-half - reach, -reach}, {half + reach, 0.1});
    s.siphpm.step_all = step_all;
    prepare(w, s);
    return s;
  };
  World wa, wb;
  Stepper sa = pile(false, wa), sb = pile(true, wb);
  double host_error = 0.0, deviation_error = 0.0, deviation_max = 0.0;
  size_t most_perturbed = 0;
  for (int n = 0; n < 12000; ++n) {  // 0.1 s: the pile falls, bounces and settles
    step(wa, sa);
    step(wb, sb);
    const auto perturbed_now = std::count(wa.subs.perturbed.begin(), wa.subs.perturbed.end(), 1);
    most_perturbed = std::max(most_perturbed, static_cast<size_t>(perturbed_now));
    for (size_t i = 0; i < wa.hosts.size(); ++i)
      host_error = std::max(host_error, std::hypot(wa.hosts.x[i] - wb.hosts.x[i], wa.hosts.y[i] - wb.hosts.y[i]) +
                                            std::abs(wa.hosts.angle[i] - wb.hosts.angle[i]) * wa.hosts.reach[i]);
    if (n % 100 != 99) continue;
    for (size_t m = 0; m < wa.subs.size(); ++m) {
      deviation_error = std::max(deviation_error, norm(deviation_of(wa, m).z - deviation_of(wb, m).z));
      deviation_max = std::max(deviation_max, norm(deviation_of(wb, m).z));
    }
  }
  std::printf("  %zu sub-spheres, at most %zu of them perturbed at once; %lld builds; host poses within %.2e d_s, "
              "deviations within %.2e of the largest (%.2e d_s)\n",
              wa.subs.size(), most_perturbed, static_cast<long long>(sa.list.builds), host_error / d_s,
              deviation_error / deviation_max, deviation_max / d_s);
  EXPECT_GT(sa.list.builds, 20);  // the perturbed lists are rebuilt from their flags at every build
  EXPECT_LT(most_perturbed, wa.subs.size() / 2);  // most sub-spheres followed their free response
  EXPECT_GT(sa.contacts.contacts, 10);            // a pile in contact
  EXPECT_LT(host_error / d_s, 1e-9);
  EXPECT_LT(deviation_error / deviation_max, 1e-9);
}

// Total momentum of hosts and sub-spheres, sum M V + sum m_p v_m. With the reaction on,
// v_m is the velocity of the last sub-sphere update (at the half step, the one the
// reaction balances), and a host receives the reaction to its sub-spheres' restoring
// impulse of a step through the two half kicks around the step's end, so at the end of
// a step half of it is still pending: the conserved total is P - (dt/2) sum R. Without
// it, v_m is the sub-sphere's velocity now.
Vec2 total_momentum(World& w, const Stepper& s, double pending_dt) {
  Vec2 p;
  for (size_t i = 0; i < w.hosts.size(); ++i) {
    p += Vec2{w.hosts.vx[i], w.hosts.vy[i]} * w.hosts.mass[i];
    if (pending_dt > 0.0) p -= Vec2{s.reaction.fx[i], s.reaction.fy[i]} * pending_dt;
  }
  if (!s.siphpm.reaction) sync_subspheres(w, s);
  const SubSpheres& b = w.subs;
  for (size_t m = 0; m < b.size(); ++m)
    p += (s.siphpm.reaction ? b.prev_v[m] : Vec2{b.vx[m], b.vy[m]}) * s.siphpm.springs[0].m_p;
  return p;
}

// A small gas of hexagons in free space (no walls, no gravity) that collide for a while.
double momentum_drift(bool reaction, double& scale) {
  World w;
  w.shapes.push_back(hexagon());
  w.gravity = {0.0, 0.0};
  const double spacing = 2.2 * w.shapes[0].decoration.max_reach;
  uint64_t state = 12345;
  auto uniform = [&] { state = state * 6364136223846793005ULL + 1442695040888963407ULL; return (state >> 11) * 0x1.0p-53; };
  for (int k = 0; k < 25; ++k) {
    add_host(w, 0, {(k % 5) * spacing, (k / 5) * spacing}, 6.0 * uniform(), 0);
    w.hosts.vx.back() = 0.3 * (uniform() - 0.5);
    w.hosts.vy.back() = 0.3 * (uniform() - 0.5);
    w.hosts.omega.back() = 20.0 * (uniform() - 0.5);
  }
  Stepper s = make_stepper(w, Model::siphpm, 10.0, RestoringIntegrator::exact, reaction, contact_dt(w.shapes[0]),
                           {-0.02, -0.02}, {0.04, 0.04});
  prepare(w, s);
  const double pending_dt = reaction ? 0.5 * s.dt : 0.0;
  const Vec2 p0 = total_momentum(w, s, 0.0);  // no restoring impulse is pending before the first step
  scale = 0.0;
  for (size_t i = 0; i < w.hosts.size(); ++i) scale += w.hosts.mass[i] * std::hypot(w.hosts.vx[i], w.hosts.vy[i]);
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    step(w, s);
    worst = std::max(worst, norm(total_momentum(w, s, pending_dt) - p0));
  }
  return worst;
}

TEST(Siphpm, ConservativeVariantConservesMomentum) {
  double scale = 0.0;
  const double drift = momentum_drift(true, scale);
  std::printf("  restoring_reaction = true: max |P - P0| / sum |p_i| = %.3e\n", drift / scale);
  EXPECT_LT(drift / scale, 1e-12);
}

// The paper's eq. 5 gives the host no reaction to R, so momentum drifts; the drift is
// the restoring impulse alone, small next to the momentum scale (below 1e-4 of it over
// the 20000 steps), where a contact force missing its reaction would give order one.
TEST(Siphpm, PaperVariantMomentumDriftIsSmallButReal) {
  double scale = 0.0;
  const double drift = momentum_drift(false, scale);
  std::printf("  restoring_reaction = false (paper eq. 5): max |P - P0| / sum |p_i| = %.3e\n", drift / scale);
  EXPECT_GT(drift / scale, 1e-9);
  EXPECT_LT(drift / scale, 1e-4);
}

}  // namespace
}  // namespace sipdem

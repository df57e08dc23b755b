// The optimised siphpm update (integrate/siphpm.cpp) against the plain reference of
// eq. 4 and 7 (integrate/siphpm_reference.hpp): random host motions and random
// sub-sphere states, one step through each, every sub-sphere's deviation compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "sipdem/integrate/siphpm.hpp"
#include "sipdem/integrate/siphpm_reference.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"

namespace sipdem {
namespace {

// Agreement to round-off: each component within this fraction of the larger of the two
// states' sizes (the deviation before and after the step, and its free-response part).
constexpr double kTolerance = 1e-12;

struct Variant {
  const char* name;
  RestoringIntegrator integrator;
  bool reaction;
  bool step_all;
};

// Hosts of two shapes, the paper's hexagon and a triangle of twice its area (each with its
// own sub-sphere mass and critical restoring damping, k_r set apart too), with random poses,
// velocities and (previous-step) forces;
// under the free response random maps, and a third of the sub-spheres perturbed with a
// random offset, rate, contact force and touching count (every sub-sphere where the
// variant steps them all).
SiphpmParams random_state(World& w, const Variant& v, std::mt19937_64& rng) {
  w.shapes.push_back(grain::host_shape({6, grain::kArea}));
  w.shapes.push_back(grain::host_shape({3, 2.0 * grain::kArea}));
  SiphpmParams p;
  p.k_c = grain::kK;
  for (size_t k = 0; k < w.shapes.size(); ++k) {
    const HostShape& hs = w.shapes[k];
    RestoringSpring& sp = p.springs.emplace_back();
    sp.m_p = 0.05 * hs.mass / static_cast<double>(hs.decoration.subspheres.size());
    sp.k_r = (10.0 + 5.0 * static_cast<double>(k)) * p.k_c;
    sp.eta_r = 2.0 * std::sqrt(sp.k_r * sp.m_p);
  }
  p.integrator = v.integrator;
  p.reaction = v.reaction;
  p.step_all = v.step_all;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&](double scale) { return Vec2{scale * u(rng), scale * u(rng)}; };
  for (int k = 0; k < 40; ++k) add_host(w, k % 2, vec(0.05), M_PI * u(rng), 0);
  allocate_free_state(w);
  Hosts& h = w.hosts;
  const double z = 1e-3 * grain::kDs;  // a deviation's size: a stiff skin's
  for (size_t i = 0; i < h.size(); ++i) {
    const HostShape& hs = w.shapes[static_cast<size_t>(h.shape[i])];
    h.vx[i] = 0.3 * u(rng);
    h.vy[i] = 0.3 * u(rng);
    h.omega[i] = 30.0 * u(rng);
    h.fx[i] = 20.0 * h.mass[i] * u(rng);  // accelerations of a few g
    h.fy[i] = 20.0 * h.mass[i] * u(rng);
    h.torque[i] = 2e4 * u(rng) / h.inv_inertia[i];
    if (uses_free_response(p)) h.free_response[i] = {vec(z), vec(z / hs.decoration.max_reach),
                                                     vec(1e3 * z), vec(1e3 * z / hs.decoration.max_reach)};
  }
  SubSpheres& b = w.subs;
  std::uniform_int_distribution<int> touching(0, max_linearised_touching + 2);
  for (size_t m = 0; m < b.size(); ++m) {
    if (!steps_every_subsphere(p) && m % 3 != 0) continue;
    b.perturbed[m] = 1;
    FreeSubSphereState& o = b.free_sub_state[m];
    o.dzeta = vec(z);
    o.dzeta_rate = vec(1e3 * z);
    if (m % 5 == 0) continue;  // perturbed with no force: decays on its own
    b.touching[m] = static_cast<int16_t>(touching(rng));
    o.force = vec(p.k_c * z);
  }
  return p;
}

double size_of(const Deviation& d, double scale) { return std::max(norm(d.z), scale * norm(d.zv)); }

void expect_matches_reference(const Variant& v) {
  std::mt19937_64 rng(2024);
  World w;
  const SiphpmParams p = random_state(w, v, rng);
  const double dt = 2e-6;
  FreeMotion free;
  index_perturbed_subspheres(w, p, free.perturbed);
  HostRotations rot;
  compute_host_rotations(w.hosts, rot);
  const Hosts& h = w.hosts;
  const SubSpheres& b = w.subs;
  std::vector<Deviation> before(b.size()), reference(b.size());
  for (size_t m = 0; m < b.size(); ++m) {
    const size_t i = static_cast<size_t>(b.host[m]);
    const AnchorMotion host{h.angle[i], h.omega[i], Vec2{h.fx[i], h.fy[i]} * h.inv_mass[i],
                            h.torque[i] * h.inv_inertia[i]};
    before[m] = deviation_of(w, m);
    reference[m] = reference_subsphere_step(host, {b.ox[m], b.oy[m]}, before[m], b.free_sub_state[m].force,
                                            b.touching[m], w.gravity, p.springs[static_cast<size_t>(h.shape[i])], p,
                                            dt);
  }
  RestoringReaction reaction;
  RestoringPropagators propagators;
  advance_subspheres_siphpm(w, free, rot, p, dt, reaction, propagators, {});
  const double rate_scale = dt;  // a rate times dt: a length, to compare with dzeta
  double worst = 0.0;
  for (size_t m = 0; m < b.size(); ++m) {
    const Deviation now = deviation_of(w, m);
    const double scale = std::max(size_of(before[m], rate_scale), size_of(reference[m], rate_scale));
    const double err = std::max(norm(now.z - reference[m].z), rate_scale * norm(now.zv - reference[m].zv));
    worst = std::max(worst, err / scale);
    ASSERT_LE(err, kTolerance * scale) << v.name << ": sub-sphere " << m << " (perturbed " << b.perturbed[m]
                                       << ", touching before " << (m % 3 == 0) << ")";
  }
  std::printf("  %s: %zu sub-spheres, largest difference %.2e of their size\n", v.name, b.size(), worst);
}

TEST(SiphpmReference, FreeResponseAndForcedStepMapMatchEq7) {
  expect_matches_reference({"exact, free response", RestoringIntegrator::exact, false, false});
}
TEST(SiphpmReference, StepAllMatchesEq7) {
  expect_matches_reference({"exact, step_all", RestoringIntegrator::exact, false, true});
}
TEST(SiphpmReference, RestoringReactionPathMatchesEq7) {
  expect_matches_reference({"exact, restoring_reaction", RestoringIntegrator::exact, true, false});
}
TEST(SiphpmReference, ExplicitIntegratorMatchesEq7) {
  expect_matches_reference({"explicit", RestoringIntegrator::explicit_, false, false});
}

}  // namespace
}  // namespace sipdem

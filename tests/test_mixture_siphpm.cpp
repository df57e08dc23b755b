// Mixtures and size distributions under siphpm: each shape's sub-spheres take their own
// mass m_p = mass_fraction M / N_s and critical damping, so a bidisperse mixture discharges
// with its counts, overlaps and restoring-spring displacements in bounds, and the restoring
// spring of each species oscillates at its own w_r = sqrt(k_r / m_p) (eq. 4, 7).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

#include "sipdem/integrate/siphpm.hpp"
#include "sipdem/io/case_file.hpp"
#include "sipdem/measure/mixing.hpp"
#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/scenario/run.hpp"

namespace {

using namespace sipdem;

// Discs of diameter ratio 1.4 (examples/hopper_bidisperse.toml's species), half of each.
const std::string bidisperse =
    "[[species]]\nname = \"small\"\nshape = \"circle\"\narea = 4.3919e-6\nfraction = 0.5\n"
    "[[species]]\nname = \"large\"\nshape = \"circle\"\narea = 8.6081e-6\nfraction = 0.5\n";

ResolvedCase siphpm_case(const std::string& species, const std::string& extra, int count) {
  const std::string text = "[particles]\ncount = " + std::to_string(count) + "\n" + species +
                           "[subspheres]\nmodel = \"siphpm\"\n" + extra +
                           "[hopper]\norifice = 0.04\n[output]\nframe_interval = 0\n";
  const LoadedCase lc = parse_case(text, "siphpm_mixture.toml");
  EXPECT_TRUE(lc.ok()) << (lc.errors.empty() ? "" : lc.errors.front().text());
  omp_set_num_threads(1);
  return lc.resolved;
}

// Each shape's spring is its own: m_p = 0.05 M / N_s, k_r = 10 k_c, eta_r = 2 sqrt(k_r m_p).
TEST(MixtureSiphpm, EachShapeHasItsOwnSubSphereMassAndDamping) {
  const ResolvedCase c = siphpm_case(bidisperse + "size_distribution = \"uniform\"\nspread = 0.05\n", "", 40);
  ASSERT_EQ(c.siphpm.springs.size(), c.shapes.size());
  ASSERT_EQ(c.shapes.size(), 21u);  // the small species' one shape, a shape per large particle
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    const HostShape& s = c.shapes[k];
    const RestoringSpring& sp = c.siphpm.springs[k];
    const double m_p = 0.05 * s.mass / static_cast<double>(s.decoration.subspheres.size());
    EXPECT_NEAR(sp.m_p, m_p, 1e-15 * m_p);
    EXPECT_NEAR(sp.k_r, 10.0 * c.k_c, 1e-15 * sp.k_r);
    EXPECT_NEAR(sp.eta_r, 2.0 * std::sqrt(sp.k_r * m_p), 1e-14 * sp.eta_r);
  }
  // discs of diameter ratio 1.4: M goes as d^2 and N_s as d, so m_p about 1.4 times heavier
  EXPECT_GT(c.siphpm.springs[1].m_p, 1.25 * c.siphpm.springs[0].m_p);
}

// A bidisperse siphpm discharge: every exit counted once per species, nothing lost, the
// overlaps within a few auto-stiffness budgets (1 % of d_s) and every restoring spring's
// displacement within the largest overlap (|dzeta| = F / k_r <= n k_c delta / k_r, with
// k_r = 10 k_c: a tenth of the overlap per touching contact).
TEST(MixtureSiphpm, BidisperseDischargesWithInvariants) {
  const ResolvedCase c = siphpm_case(bidisperse, "", 60);
  int exits = 0;
  double worst_dzeta = 0.0, worst_overlap = 0.0;
  RunCallbacks cb;
  cb.exit = [&](const ExitEvent& e) {
    ++exits;
    ASSERT_EQ(e.species_discharged.size(), 2u);
    EXPECT_EQ(e.species_discharged[0] + e.species_discharged[1], e.discharged);
  };
  cb.series = [&](const SeriesRow& r) {
    EXPECT_EQ(r.in_bed + r.discharged, 60) << "at t = " << r.t;
    worst_dzeta = std::max(worst_dzeta, r.max_dzeta_ds);
    worst_overlap = std::max(worst_overlap, r.max_overlap_ds);
  };
  const RunResult res = run_to_end(c, cb);
  ASSERT_EQ(res.stop_reason, "empty");
  EXPECT_EQ(exits, 60);
  const std::vector<int> out = species_counts(res.exit_species, 2);
  EXPECT_EQ(out, (std::vector<int>{30, 30}));
  EXPECT_GT(worst_dzeta, 0.0);
  EXPECT_LT(res.max_overlap_ds, 0.05);
  EXPECT_LE(res.max_dzeta_ds, res.max_overlap_ds);
  EXPECT_LE(worst_dzeta, worst_overlap);
}

// The restoring spring of each species, undamped (restoring_damping = 0) and on a host at
// rest in free space: a sub-sphere set off its anchor oscillates at w_r = sqrt(k_r / m_p) of
// its own species, m_p = 0.05 M / N_s. The period, from 20 zero crossings sampled 100 times
// a period and interpolated linearly, within 1e-4 of 2 pi / w_r; the species' periods differ
// by sqrt(1.4) - 1 = 18 %.
TEST(MixtureSiphpm, EachSpeciesRestoringSpringHasItsFrequency) {
  const ResolvedCase probe = siphpm_case(bidisperse, "restoring_damping = 0.0\n", 2);
  const double k_r = 10.0 * probe.k_c;
  const auto period_of = [&](size_t k) {
    const HostShape& s = probe.shapes[k];
    return 2.0 * M_PI * std::sqrt(0.05 * s.mass / static_cast<double>(s.decoration.subspheres.size()) / k_r);
  };
  const double t_small = period_of(0);
  const ResolvedCase c =
      siphpm_case(bidisperse, fmt::format("restoring_damping = 0.0\n[simulation]\ndt = {:.17g}\n", t_small / 100.0), 2);
  Stepper s = case_stepper(c);
  World w;
  w.shapes = c.shapes;
  w.gravity = {0.0, 0.0};
  add_host(w, 0, {-0.01, 0.0}, 0.0, 0);
  add_host(w, 1, {0.01, 0.0}, 0.0, 0);
  s.neighbor.lo = {-0.05, -0.05};
  s.neighbor.hi = {0.05, 0.05};
  prepare(w, s);
  const double z0 = 1e-3 * c.def.subspheres.diameter;
  std::vector<size_t> probe_sub;
  for (size_t i = 0; i < 2; ++i) {
    const size_t m = static_cast<size_t>(w.hosts.sub_begin[i]);
    w.subs.free_sub_state[m].dzeta = {z0, 0.0};
    w.subs.perturbed[m] = 1;
    probe_sub.push_back(m);
  }
  rebuild_neighbors(w, s);
  std::vector<std::vector<double>> crossings(2);
  std::vector<double> last(2, z0);
  for (int n = 1; n <= 2200 && (crossings[0].size() < 21 || crossings[1].size() < 21); ++n) {
    step(w, s);
    for (size_t i = 0; i < 2; ++i) {
      const size_t m = probe_sub[i];
      const double z = deviation_of(w, m).z.x;
      if ((last[i] > 0.0) != (z > 0.0)) crossings[i].push_back((n - 1 + last[i] / (last[i] - z)) * s.dt);
      last[i] = z;
    }
  }
  for (size_t i = 0; i < 2; ++i) {
    ASSERT_GE(crossings[i].size(), 21u) << "species " << i;
    const double period = (crossings[i][20] - crossings[i][0]) / 10.0;
    EXPECT_NEAR(period, period_of(i), 1e-4 * period_of(i)) << "species " << i;
  }
  EXPECT_GT(period_of(1), 1.15 * period_of(0));
}

}  // namespace

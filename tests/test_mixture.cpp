// Mixtures ([[species]]): the poured counts follow the fractions exactly, the size
// distributions have the mean and spread asked for, the per-species exits and flow rates
// add up to the totals, one species described as a [[species]] runs as [particles] does,
// and a mixture's checkpoint continues bit for bit.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "sipdem/io/summary.hpp"
#include "sipdem/measure/mixing.hpp"
#include "sipdem/scenario/run.hpp"

namespace {

using namespace sipdem;

// The small hopper (examples/small_hopper.toml's settings) with a 40 mm orifice and the given
// species, on one thread.
ResolvedCase mixture(const std::string& species, int count) {
  const std::string text = "[particles]\ncount = " + std::to_string(count) + "\n" + species +
                           "[hopper]\norifice = 0.04\n[output]\nframe_interval = 0\n";
  const LoadedCase lc = parse_case(text, "mixture.toml");
  EXPECT_TRUE(lc.ok()) << (lc.errors.empty() ? "" : lc.errors.front().text());
  omp_set_num_threads(1);
  return lc.resolved;
}

const std::string circle_hexagon =
    "[[species]]\nname = \"circle\"\nshape = \"circle\"\nfraction = 0.5\nfriction = 0.3\n"
    "[[species]]\nname = \"hexagon\"\nsides = 6\nfraction = 0.5\nfriction = 0.6\n";

std::vector<int> host_species(const World& w) {
  std::vector<int32_t> s;
  for (size_t i = 0; i < w.hosts.size(); ++i) s.push_back(w.shapes[static_cast<size_t>(w.hosts.shape[i])].species);
  return species_counts(s, 3);
}

// 0.5, 0.3, 0.2 of 301: floors 150, 90, 60 (300), and the one left goes to the largest
// remainder (0.5 of the first species).
TEST(Mixture, PouredCountsFollowTheFractionsExactly) {
  const ResolvedCase c = mixture(
      "[[species]]\nfraction = 0.5\nshape = \"circle\"\n[[species]]\nfraction = 0.3\n[[species]]\nfraction = 0.2\n"
      "sides = 4\n",
      301);
  ASSERT_EQ(c.species.size(), 3u);
  EXPECT_EQ(c.species[0].count, 151);
  EXPECT_EQ(c.species[1].count, 90);
  EXPECT_EQ(c.species[2].count, 60);
  const RunState st = start_run(c);
  ASSERT_EQ(st.world.hosts.size(), 301u);
  EXPECT_EQ(host_species(st.world), (std::vector<int>{151, 90, 60}));
  // mixed: species 0 fills neither the bottom half of the lattice nor the top
  int low = 0;
  for (size_t i = 0; i < 150; ++i) low += st.world.shapes[static_cast<size_t>(st.world.hosts.shape[i])].species == 0;
  EXPECT_GT(low, 50);
  EXPECT_LT(low, 100);
}

TEST(Mixture, CountsGiveTheTotal) {
  const LoadedCase lc = parse_case("[[species]]\ncount = 70\n[[species]]\ncount = 30\nshape = \"circle\"\n", "c.toml");
  ASSERT_TRUE(lc.ok()) << lc.errors.front().text();
  EXPECT_EQ(lc.def.particles.count, 100);
  EXPECT_EQ(lc.resolved.charge.size(), 100u);
}

// The sample mean and relative standard deviation of d_eq against the setting, within four
// standard errors of N = 20000 draws: sd/sqrt(N) for the mean, and s sqrt((kurtosis - 1) / 4N)
// for the standard deviation s (kurtosis 1.8 for the uniform, w^4 + 2w^3 + 3w^2 - 3 with
// w = 1 + spread^2 for the lognormal).
TEST(Mixture, SizeDistributionsHaveTheMeanAndSpreadAsked) {
  const double spread = 0.2, n = 20000;
  for (SizeDistribution d : {SizeDistribution::uniform, SizeDistribution::lognormal}) {
    SpeciesDef s;
    s.particles.area = 6.5e-6;
    s.count = static_cast<int>(n);
    s.size_distribution = d;
    s.spread = spread;
    const std::vector<double> v = species_diameters(s, 7, 0);
    const double d_eq = std::sqrt(4.0 * s.particles.area / std::numbers::pi);
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
    double var = 0.0;
    for (double x : v) var += (x - mean) * (x - mean);
    const double sd = std::sqrt(var / (n - 1)) / d_eq;
    const double w = 1.0 + spread * spread;
    const double kurtosis = d == SizeDistribution::uniform ? 1.8 : w * w * w * w + 2 * w * w * w + 3 * w * w - 3;
    SCOPED_TRACE(to_string(d));
    EXPECT_NEAR(mean / d_eq, 1.0, 4.0 * spread / std::sqrt(n));
    EXPECT_NEAR(sd, spread, 4.0 * spread * std::sqrt((kurtosis - 1.0) / (4.0 * n)));
    if (d == SizeDistribution::uniform) {  // bounds d_eq (1 +- sqrt(3) spread)
      EXPECT_LE(*std::max_element(v.begin(), v.end()), d_eq * (1.0 + std::sqrt(3.0) * spread));
      EXPECT_GE(*std::min_element(v.begin(), v.end()), d_eq * (1.0 - std::sqrt(3.0) * spread));
    }
  }
}

// Each particle of a sized species has its own shape, of area pi d^2 / 4 from the draws.
TEST(Mixture, SizedSpeciesGiveOneShapePerParticle) {
  const ResolvedCase c = mixture(
      "[[species]]\nfraction = 1.0\nshape = \"circle\"\nsize_distribution = \"lognormal\"\nspread = 0.1\n", 200);
  ASSERT_EQ(c.shapes.size(), 200u);
  const std::vector<double> d = species_diameters(c.species[0], c.def.simulation.seed, 0);
  for (size_t k = 0; k < d.size(); ++k)
    EXPECT_DOUBLE_EQ(c.shapes[k].shape.area, 0.25 * std::numbers::pi * d[k] * d[k]);
  std::vector<int32_t> charge = c.charge;
  std::sort(charge.begin(), charge.end());
  for (size_t k = 0; k < charge.size(); ++k) EXPECT_EQ(charge[k], static_cast<int32_t>(k)) << "each shape once";
}

// Friction of a pair: the geometric mean of the species'.
TEST(Mixture, PairFrictionIsTheGeometricMean) {
  const ResolvedCase c = mixture(circle_hexagon, 20);
  const Stepper s = case_stepper(c);
  ASSERT_EQ(s.contact.pair_mu.size(), 4u);
  EXPECT_DOUBLE_EQ(s.contact.pair_mu[0], 0.3);
  EXPECT_DOUBLE_EQ(s.contact.pair_mu[1], std::sqrt(0.18));
  EXPECT_DOUBLE_EQ(s.contact.pair_mu[2], std::sqrt(0.18));
  EXPECT_DOUBLE_EQ(s.contact.pair_mu[3], 0.6);
}

// The exits of each species add up to the total at every exit, and so do the flow rates.
TEST(Mixture, PerSpeciesExitsAndFlowRatesSumToTheTotals) {
  const ResolvedCase c = mixture(circle_hexagon, 120);
  int exits = 0;
  RunCallbacks cb;
  cb.exit = [&](const ExitEvent& e) {
    ++exits;
    ASSERT_EQ(e.species_discharged.size(), 2u);
    EXPECT_EQ(e.species_discharged[0] + e.species_discharged[1], e.discharged);
  };
  const RunResult res = run_to_end(c, cb);
  ASSERT_EQ(res.stop_reason, "empty");
  EXPECT_EQ(exits, 120);
  const nlohmann::json j = summary_json(c, res, RunInfo{1.0, 1, 0});
  ASSERT_EQ(j["species"].size(), 2u);
  EXPECT_EQ(j["species"][0]["inserted"].get<int>(), 60);
  EXPECT_EQ(j["species"][0]["discharged"].get<int>() + j["species"][1]["discharged"].get<int>(), 120);
  const double total = j["flow_rate_particles_per_second"].get<double>();
  const double sum = j["species"][0]["flow_rate_particles_per_second"].get<double>() +
                     j["species"][1]["flow_rate_particles_per_second"].get<double>();
  EXPECT_NEAR(sum, total, 1e-9 * total);
  EXPECT_GT(j["species"][0]["flow_rate_particles_per_second"].get<double>(), 0.1 * total);
}

// One species as a [[species]] table is the case of [particles]: the same run bit for bit.
TEST(Mixture, OneSpeciesTableRunsAsParticles) {
  const std::string tail = "[hopper]\norifice = 0.04\n[output]\nframe_interval = 0\n";
  const LoadedCase a = parse_case("[particles]\ncount = 60\nsides = 5\n[contact]\nfriction = 0.4\n" + tail, "a.toml");
  const LoadedCase b = parse_case(
      "[particles]\ncount = 60\n[[species]]\nsides = 5\nfraction = 1.0\nfriction = 0.4\n" + tail, "b.toml");
  ASSERT_TRUE(a.ok() && b.ok());
  omp_set_num_threads(1);
  const RunResult ra = run_to_end(a.resolved, {}), rb = run_to_end(b.resolved, {});
  EXPECT_EQ(ra.fingerprint, rb.fingerprint);
  EXPECT_EQ(ra.exit_times, rb.exit_times);
  EXPECT_EQ(a.resolved.dt, b.resolved.dt);
  EXPECT_EQ(a.resolved.k_c, b.resolved.k_c);
}

// A mixture with a size distribution, 400 steps in: decoded, it continues as the original.
TEST(Mixture, CheckpointContinuesBitForBit) {
  const ResolvedCase c = mixture(
      circle_hexagon + "size_distribution = \"uniform\"\nspread = 0.1\n", 60);
  RunState st = start_run(c);
  advance_run(st, c, {}, 400);
  const uint64_t fp = case_fingerprint(c);
  Checkpoint cp = decode_checkpoint(encode_checkpoint(fp, st, {}), fp);
  advance_run(st, c, {}, 400);
  advance_run(cp.state, c, {}, 400);
  EXPECT_EQ(encode_checkpoint(fp, cp.state, {}), encode_checkpoint(fp, st, {}));
}

// The Lacey index: 0 for two species in separate cells, about 1 for a random mixture.
TEST(Mixture, LaceyIndexSpansSegregatedToMixed) {
  World w;
  w.shapes.resize(2);
  w.shapes[1].species = 1;
  HostShape& a = w.shapes[0];
  a.decoration.subspheres = {{{0.0, 0.0}, 1e-3}};
  w.shapes[1].decoration = a.decoration;
  a.mass = w.shapes[1].mass = 1.0;
  a.inertia = w.shapes[1].inertia = 1.0;
  for (int i = 0; i < 100; ++i) add_host(w, i < 50 ? 0 : 1, {(i < 50 ? 0.005 : 0.015), 0.005}, 0.0, 0);
  EXPECT_NEAR(lacey_index(w, 0.01), 0.0, 1e-12);
  World m = w;
  for (size_t i = 0; i < m.hosts.size(); ++i) m.hosts.x[i] = (i % 2 == 0) ? 0.005 : 0.015;  // 25 + 25 in each cell
  EXPECT_GT(lacey_index(m, 0.01), 1.0 - 1e-12);
}

}  // namespace

// The outlet profile and the residual heap: the self-similar fit against exact and
// perturbed profiles, the band's solid fraction and mass-weighted velocity against
// squares placed by hand, the heap's angles against a synthetic heap of known slopes,
// and both measures from discharges of discs.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/outlet_table.hpp"
#include "sipdem/io/summary.hpp"
#include "sipdem/measure/heap.hpp"
#include "sipdem/measure/outlet_profile.hpp"
#include "sipdem/scenario/run.hpp"
#include "sipdem/world/gravity.hpp"

namespace sipdem {
namespace {

// Bin centres across the orifice, as outlet_profile gives them.
std::vector<double> centres(int bins) {
  std::vector<double> x;
  for (int k = 0; k < bins; ++k) x.push_back((k + 0.5) / bins - 0.5);
  return x;
}

TEST(SelfSimilarFit, RecoversTheExactProfile) {
  const std::vector<double> x = centres(12);
  std::vector<double> v;
  for (double u : x) v.push_back(0.37 * std::sqrt(1.0 - 4.0 * u * u));
  const auto fit = fit_self_similar(x, v);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->v0, 0.37, 1e-12);
  EXPECT_NEAR(fit->r2, 1.0, 1e-12);
  EXPECT_EQ(fit->bins, 12);
}

// +-8 % alternating about the exact form: v0 is still recovered to within the
// perturbation's mean (the signs nearly cancel), and R^2 drops below 1.
TEST(SelfSimilarFit, NoisyProfileHasLowerR2) {
  const std::vector<double> x = centres(12);
  std::vector<double> v;
  for (size_t k = 0; k < x.size(); ++k)
    v.push_back(0.37 * std::sqrt(1.0 - 4.0 * x[k] * x[k]) * (k % 2 == 0 ? 1.08 : 0.92));
  const auto fit = fit_self_similar(x, v);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->v0, 0.37, 0.01);
  EXPECT_LT(fit->r2, 0.99);
  EXPECT_GT(fit->r2, 0.8);
  // A flat profile is not of the form: much lower R^2.
  const auto flat = fit_self_similar(x, std::vector<double>(12, 0.3));
  ASSERT_TRUE(flat);
  EXPECT_LT(flat->r2, 0.5);
}

TEST(SelfSimilarFit, NeedsThreePoints) {
  EXPECT_FALSE(fit_self_similar({-0.1, 0.1}, {0.3, 0.3}));
  EXPECT_FALSE(fit_self_similar({}, {}));
}

// Squares of side s, one host shape, mass from the area.
World square_world(double side) {
  World w;
  HostShape hs;
  hs.shape = {4, side * side};
  hs.mass = 2500.0 * side * side * 2.877e-3;
  hs.inertia = hs.mass * side * side / 6.0;
  w.shapes.push_back(hs);
  return w;
}

// Orifice 4 s in 4 bins of width s, band s high: a square at a bin's centre fills it; a
// square straddling two bins gives each half its area and its velocity; a second sample
// with the bins empty halves the solid fractions and leaves the velocities.
TEST(OutletProfile, SolidFractionAndVelocityOfSquaresInTheBand) {
  const double s = 0.003;
  const OutletBand band{4 * s, s, 4};
  World w = square_world(s);
  add_host(w, 0, {-1.5 * s, 0.0}, 0.0, 0);  // bin 0, at rest
  add_host(w, 0, {s, 0.0}, 0.0, 0);         // half in bin 2, half in bin 3
  w.hosts.vy[1] = -0.5;
  add_host(w, 0, {0.0, 5.0 * s}, 0.0, 0);   // above the band: not counted
  w.hosts.vy[2] = -9.0;
  OutletSums sums;
  sample_outlet(w, band, sums);
  std::vector<OutletBin> p = outlet_profile(sums, band);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p[0].x_over_D, -0.375, 1e-12);
  EXPECT_NEAR(p[0].solid_fraction, 1.0, 1e-9);
  EXPECT_NEAR(*p[0].v_y, 0.0, 1e-12);
  EXPECT_FALSE(p[1].v_y);
  EXPECT_EQ(p[1].solid_fraction, 0.0);
  for (size_t k : {2u, 3u}) {
    EXPECT_NEAR(p[k].solid_fraction, 0.5, 1e-9);
    EXPECT_NEAR(*p[k].v_y, -0.5, 1e-12);
  }
  for (size_t i = 0; i < w.hosts.size(); ++i) w.hosts.y[i] += 10.0 * s;
  sample_outlet(w, band, sums);
  p = outlet_profile(sums, band);
  EXPECT_EQ(sums.samples, 2);
  EXPECT_NEAR(p[0].solid_fraction, 0.5, 1e-9);
  EXPECT_NEAR(p[2].solid_fraction, 0.25, 1e-9);
  EXPECT_NEAR(*p[2].v_y, -0.5, 1e-12);
  EXPECT_EQ(p[2].occupied, 1);
}

// The table has a row per bin with the fitted form beside it, an empty v_y where no solid
// passed; the plot has a point per bin with a velocity, the fit and the solid fraction.
TEST(OutletProfile, TableAndPlotOfAProfile) {
  const std::vector<OutletBin> p = {{-0.25, -0.3, 0.5, 4}, {0.0, std::nullopt, 0.0, 0}, {0.25, -0.3, 0.5, 4}};
  const SelfSimilarFit fit{0.4, 0.9, 2};
  const std::string csv = outlet_profile_csv(p, fit);
  EXPECT_EQ(csv, std::string(outlet_profile_header) + "\n-0.25,-0.3,0.5,4,-0.34641\n0,,0,0,-0.4\n0.25,-0.3,0.5,4,-0.34641\n");
  const std::string svg = outlet_profile_svg(p, fit, "t");
  size_t points = 0;
  for (size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++points;
  EXPECT_EQ(points, 2u);
  EXPECT_NE(svg.find("id=\"series-fit\""), std::string::npos);
  EXPECT_NE(svg.find("id=\"series-solid-fraction\""), std::string::npos);
  EXPECT_EQ(outlet_profile_svg(p, std::nullopt, "t").find("id=\"series-fit\""), std::string::npos);
}

// One small square per column of width c, its top on y = tan(a) (|x| - x0) with 25 deg on
// the left and 30 deg on the right: the fitted angles are those, on straight lines; the
// columns beside the orifice and the walls are left out.
TEST(ResidualHeap, AnglesOfASyntheticHeap) {
  const double c = 0.003, width = 40 * c, orifice = 6 * c, side = 0.8 * c;
  World w = square_world(side);
  const double left = std::tan(25.0 * std::numbers::pi / 180.0), right = std::tan(30.0 * std::numbers::pi / 180.0);
  for (int k = 0; k < 40; ++k) {
    const double x = -0.5 * width + (k + 0.5) * c;
    if (std::abs(x) < 0.5 * orifice) continue;
    const double top = (x < 0.0 ? left : right) * (std::abs(x) - 0.5 * orifice) + side;
    add_host(w, 0, {x, top - 0.5 * side}, 0.0, 0);
  }
  const ResidualHeap h = residual_heap(w, width, orifice, c);
  ASSERT_TRUE(h.left && h.right);
  EXPECT_NEAR(h.left->angle_deg, 25.0, 1e-9);
  EXPECT_NEAR(h.right->angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(h.left->fit.r2, 1.0, 1e-12);
  // Columns with centres in [D/2 + 2c, W/2 - 2c]: 20 - 3 - 2 - 2 = 13 per side.
  EXPECT_EQ(h.left->fit.points, 13);
  EXPECT_EQ(h.right->fit.points, 13);
}

TEST(ResidualHeap, TooFewColumnsGiveNoAngle) {
  const double c = 0.003;
  World w = square_world(0.8 * c);
  add_host(w, 0, {0.03, 0.01}, 0.0, 0);
  const ResidualHeap h = residual_heap(w, 0.12, 0.02, c);
  EXPECT_FALSE(h.left);
  EXPECT_FALSE(h.right);
}

// A flat-bottomed silo of discs (d_eq = 2.88 mm) from the small example.
ResolvedCase disc_silo(std::vector<std::string> more) {
  std::vector<std::string> set = {"particles.shape=\"circle\"", "hopper.base_angle=0", "output.frame_interval=0"};
  set.insert(set.end(), more.begin(), more.end());
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml", set);
  EXPECT_TRUE(lc.ok());
  return lc.resolved;
}

// 600 discs through an outlet of 8.7 d_eq with refill, the bed 2.4 outlet widths deep,
// profiles from 1 s of flow: the self-similar form holds (R^2 >= 0.95), and
// v0 / sqrt(g D) is of order one (Janda et al. find v0 = sqrt(gamma g D), gamma of order 1).
TEST(OutletProfile, DiscsThroughAWideOutletFollowTheSelfSimilarForm) {
  const ResolvedCase c = disc_silo({"particles.count=600", "hopper.width=0.08", "hopper.height=0.25",
                                    "hopper.orifice=0.025", "hopper.refill=true", "output.series_interval=0.05"});
  omp_set_num_threads(1);
  RunState st = start_run(c);
  while (!st.done && !(st.result.t_open >= 0.0 && st.world.time > st.result.t_open + 1.0)) advance_run(st, c, {}, 2000);
  ASSERT_GE(st.result.t_open, 0.0);
  EXPECT_GT(st.result.reinserted, 600) << "the silo did not flow steadily";
  const nlohmann::json j = summary_json(c, st.result, {});
  SCOPED_TRACE(j["outlet"].dump());
  EXPECT_GT(j["outlet"]["samples"].get<int>(), 50000);  // every step of the flow
  ASSERT_TRUE(j["outlet"]["r2"].is_number());
  EXPECT_GE(j["outlet"]["r2"].get<double>(), 0.95);
  const double v0 = j["outlet"]["v0"].get<double>();
  EXPECT_NEAR(j["outlet"]["v0_over_sqrt_gD"].get<double>(), v0 / std::sqrt(standard_gravity * 0.025), 1e-12);
  EXPECT_GT(v0 / std::sqrt(standard_gravity * 0.025), 0.4);
  EXPECT_LT(v0 / std::sqrt(standard_gravity * 0.025), 1.5);
}

// 500 hexagons with mu = 0.5 discharged from a flat-bottomed silo through 12 d_eq until
// the flow stops: a heap on each side of the orifice at an angle in the range of piles of
// frictional polygons (25-40 deg in 2D), on a fair straight line. One side of one
// realisation scatters by about 10 deg (25-50 deg over seeds 1-4), so the angles are the
// means of four seeds.
TEST(ResidualHeap, FlatSiloOfHexagonsLeavesAHeapAtAPhysicalAngle) {
  std::map<std::string, double> mean_angle;
  for (const char* seed : {"simulation.seed=1", "simulation.seed=2", "simulation.seed=3", "simulation.seed=4"}) {
    const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml",
                                    {"particles.count=500", "hopper.base_angle=0", "hopper.width=0.12",
                                     "hopper.height=0.15", "hopper.orifice=0.035", "hopper.clog_time=0.5",
                                     "output.frame_interval=0", seed});
    ASSERT_TRUE(lc.ok());
    const ResolvedCase& c = lc.resolved;
    omp_set_num_threads(1);
    const RunResult r = run_to_end(c, {});
    ASSERT_EQ(r.stop_reason, "clogged") << seed;
    EXPECT_GT(r.discharged, 100) << seed;
    const nlohmann::json j = summary_json(c, r, {});
    SCOPED_TRACE(std::string(seed) + " " + j["heap"].dump());
    for (const char* side : {"angle_left_deg", "angle_right_deg", "angle_mean_deg"}) {
      ASSERT_TRUE(j["heap"][side].is_number()) << side;
      mean_angle[side] += 0.25 * j["heap"][side].get<double>();
    }
    for (const char* side : {"left", "right"}) {
      EXPECT_GT(j["heap"][side]["r2"].get<double>(), 0.7) << side;
      EXPECT_GE(j["heap"][side]["columns"].get<int>(), 8) << side;
    }
  }
  for (const auto& [side, angle] : mean_angle) {
    EXPECT_GT(angle, 20.0) << side;
    EXPECT_LT(angle, 45.0) << side;
  }
}

}  // namespace
}  // namespace sipdem

// Measures and scenario geometry against exact values: the flow-rate fit, discharge
// times, the hopper's interior area, and the pour lattice.
#include <gtest/gtest.h>

#include <cmath>

#include "sipdem/geometry/decoration.hpp"
#include "sipdem/measure/bed.hpp"
#include "sipdem/measure/discharge.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"
#include "sipdem/scenario/pour.hpp"

namespace sipdem {
namespace {

TEST(FlowRateFit, RecoversTheSlopeOfASteadyDischarge) {
  // 1000 exits at exactly 400 per second after a 0.1 s start-up delay.
  std::vector<double> t;
  for (int i = 1; i <= 1000; ++i) t.push_back(0.1 + i / 400.0);
  const auto fit = fit_flow_rate(t, 1000);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->particles_per_second, 400.0, 1e-9);
  EXPECT_EQ(fit->points, 601);  // fractions 0.2 .. 0.8 inclusive
}

TEST(FlowRateFit, UsesOnlyTheTwentyToEightyPercentWindow) {
  // Slow start and slow tail (200/s) around a steady 500/s middle: the fit sees only the middle.
  std::vector<double> t;
  double now = 0.0;
  for (int i = 1; i <= 1000; ++i) {
    const double f = i / 1000.0;
    now += (f < 0.2 || f > 0.8) ? 1.0 / 200.0 : 1.0 / 500.0;
    t.push_back(now);
  }
  const auto fit = fit_flow_rate(t, 1000);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->particles_per_second, 500.0, 1.0);
}

TEST(FlowRateFit, NeedsExitsInTheWindow) {
  EXPECT_FALSE(fit_flow_rate({0.1, 0.2}, 100));  // a clog after 2 % discharged
}

TEST(DischargeTimes, TimeToFractionIsTheExitOfThatParticle) {
  const std::vector<double> t = {0.5, 1.0, 1.5, 2.0};
  EXPECT_DOUBLE_EQ(*time_to_fraction(t, 4, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(*time_to_fraction(t, 4, 0.9), 2.0);
  EXPECT_FALSE(time_to_fraction(t, 8, 0.9));
}

TEST(HopperGeometry, InteriorAreaIsTheFunnelTrapezoidPlusTheBin) {
  HopperDef d;
  d.width = 0.2;
  d.height = 0.65;
  d.base_angle = 70.0;
  d.orifice = 0.03;
  const HopperGeometry g(d);
  const double t = std::tan(70.0 * M_PI / 180.0);
  EXPECT_NEAR(g.y_shoulder, 0.085 * t, 1e-15);
  // Trapezoid of parallel sides D and W, height y_shoulder.
  EXPECT_NEAR(g.interior_area_below(g.y_shoulder), 0.5 * (0.03 + 0.2) * g.y_shoulder, 1e-15);
  EXPECT_NEAR(g.interior_area_below(0.5), 0.5 * (0.03 + 0.2) * g.y_shoulder + 0.2 * (0.5 - g.y_shoulder), 1e-15);
  for (double y : {0.01, 0.1, 0.2, 0.3, 0.6}) EXPECT_NEAR(g.height_for_area(g.interior_area_below(y)), y, 1e-12);
  EXPECT_DOUBLE_EQ(g.interior_width(0.0), 0.03);
  EXPECT_DOUBLE_EQ(g.interior_width(1.0), 0.2);
  const auto walls = g.walls(0.5);
  ASSERT_EQ(walls.size(), 5u);
  EXPECT_DOUBLE_EQ(walls[HopperGeometry::plug_wall].a.x, -0.015);  // the plug spans the orifice
  EXPECT_DOUBLE_EQ(walls[HopperGeometry::plug_wall].b.x, 0.015);
}

TEST(Pour, SitesLieInsideTheHopperAndDoNotOverlap) {
  HopperDef d;
  const HopperGeometry g(d);
  const Decoration dec = decorate({6, 6.5e-6}, 3.6e-4, Placement::on_border);
  const auto sites = pour_sites(g, dec.max_reach, 7, 2000);
  ASSERT_EQ(sites.size(), 2000u);
  for (size_t i = 0; i < sites.size(); ++i) {
    const Vec2 p = sites[i].position;
    EXPECT_GT(p.y, dec.max_reach);  // above the plug
    EXPECT_LT(p.y + dec.max_reach, g.height);
    // Clear of the walls: normal distance to each wall segment beyond the bounding radius.
    for (const Wall& w : g.walls(0.5)) {
      const Vec2 ab = w.b - w.a;
      const double s = std::clamp(dot(p - w.a, ab) / dot(ab, ab), 0.0, 1.0);
      EXPECT_GT(norm(p - (w.a + ab * s)), dec.max_reach) << "site " << i;
    }
    for (size_t j = i + 1; j < std::min(sites.size(), i + 80); ++j)
      EXPECT_GT(norm(p - sites[j].position), 2.0 * dec.max_reach) << i << " " << j;
  }
}

TEST(Pour, SameSeedSamePourOtherSeedOther) {
  const HopperGeometry g{HopperDef{}};
  const auto a = pour_sites(g, 1.7e-3, 3, 100), b = pour_sites(g, 1.7e-3, 3, 100), c = pour_sites(g, 1.7e-3, 4, 100);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position.x, b[i].position.x);
    EXPECT_EQ(a[i].angle, b[i].angle);
  }
  EXPECT_NE(a[5].angle, c[5].angle);
}

TEST(BedState, KineticEnergyAndSurfaceOfAKnownState) {
  Hosts h;
  for (int i = 0; i < 100; ++i) {
    h.x.push_back(0.0);
    h.y.push_back(0.001 * i);
    h.vx.push_back(1.0);
    h.vy.push_back(0.0);
    h.omega.push_back(2.0);
    h.mass.push_back(1.0);
    h.inv_inertia.push_back(4.0);  // I = 0.25
    h.reach.push_back(0.01);
  }
  const BedState s = bed_state(h, 0.0005);  // the first host is below the floor
  EXPECT_EQ(s.hosts, 99);
  EXPECT_NEAR(s.kinetic_energy, 99 * (0.5 + 0.5 * 0.25 * 4.0), 1e-12);
  EXPECT_NEAR(s.rms_speed, std::sqrt(2.0 * s.kinetic_energy / 99), 1e-12);
  // 98th percentile of heights 0.001..0.099 (index 96 of 0..98) plus the reach.
  EXPECT_NEAR(s.surface, 0.097 + 0.01, 1e-12);
}

}  // namespace
}  // namespace sipdem

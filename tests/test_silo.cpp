// The flat-bottomed silo and the obstacle above its orifice: the walls, the orifice and
// the obstacle against their closed forms, a pour clear of the obstacle, and a discharge
// whose particles never press into the obstacle beyond the contact bound.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "sipdem/measure/mixing.hpp"
#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"
#include "sipdem/scenario/pour.hpp"
#include "sipdem/scenario/run.hpp"

namespace {

using namespace sipdem;

TEST(FlatSilo, FloorOrificeAndAreaAreThoseOfARectangle) {
  const HopperGeometry g(HopperDef{.width = 0.1, .height = 0.3, .base_angle = 0.0, .orifice = 0.02});
  EXPECT_EQ(g.y_shoulder, 0.0);
  const auto walls = g.walls(0.5);
  ASSERT_EQ(walls.size(), 5u);
  // The floor: y = 0 from the orifice edges +-D/2 out to the side walls +-W/2.
  EXPECT_EQ(walls[0].a.x, -0.01);
  EXPECT_EQ(walls[0].b.x, -0.05);
  EXPECT_EQ(walls[1].a.x, 0.01);
  EXPECT_EQ(walls[1].b.x, 0.05);
  for (int k : {0, 1}) {
    EXPECT_EQ(walls[k].a.y, 0.0);
    EXPECT_EQ(walls[k].b.y, 0.0);
  }
  EXPECT_EQ(walls[2].a.x, -0.05);  // side walls from the floor to H
  EXPECT_EQ(walls[3].b.y, 0.3);
  EXPECT_EQ(walls[HopperGeometry::plug_wall].a.x, -0.01);
  EXPECT_EQ(walls[HopperGeometry::plug_wall].b.x, 0.01);
  // The interior is the rectangle W x y: its area, and the height that holds an area.
  for (double y : {0.01, 0.1, 0.25}) {
    EXPECT_NEAR(g.interior_area_below(y), 0.1 * y, 1e-15);
    EXPECT_NEAR(g.height_for_area(0.1 * y), y, 1e-15);
    EXPECT_EQ(g.interior_width(y), 0.1);
  }
  EXPECT_EQ(g.interior_area_below(0.0), 0.0);
}

// A disc centred at lowest_clear_centre(x, r) touches the inclined wall beside it: its
// centre is r from the wall's line; on a flat floor the height is r.
TEST(HopperWalls, LowestClearCentreIsOneRadiusFromTheInclinedWall) {
  const HopperGeometry g(HopperDef{.width = 0.2, .height = 0.65, .base_angle = 70.0, .orifice = 0.03});
  const Wall right = g.walls(0.5)[HopperGeometry::right_bottom_wall];
  const Vec2 along = (right.b - right.a) * (1.0 / std::hypot(right.b.x - right.a.x, right.b.y - right.a.y));
  for (double x : {0.03, 0.05, -0.08}) {
    const double r = 1.5e-3, y = g.lowest_clear_centre(x, r);
    const Vec2 p{std::abs(x), y};
    const Vec2 d = p - right.a;
    EXPECT_NEAR(std::abs(d.x * along.y - d.y * along.x), r, 1e-15) << "x = " << x;
    EXPECT_LT(y, g.y_shoulder);
  }
  const HopperGeometry flat(HopperDef{.width = 0.1, .height = 0.3, .base_angle = 0.0, .orifice = 0.02});
  EXPECT_EQ(flat.lowest_clear_centre(0.04, 1.5e-3), 1.5e-3);
}

TEST(Obstacle, DiscIsOneDiscWallCentredAboveTheOrifice) {
  ObstacleDef o{ObstacleShape::disc, 0.02, 0.0, 0.05};
  const HopperGeometry g(HopperDef{}, o);
  const auto walls = g.walls(0.4);
  ASSERT_EQ(walls.size(), 6u);
  const Wall& w = walls[HopperGeometry::obstacle_wall];
  EXPECT_EQ(w.a.x, 0.0);
  EXPECT_EQ(w.a.y, 0.05);
  EXPECT_EQ(w.b.x, w.a.x);
  EXPECT_EQ(w.b.y, w.a.y);
  EXPECT_EQ(w.radius, 0.01);
  EXPECT_EQ(w.friction, 0.4);
  EXPECT_TRUE(w.active);
  // Clearance: distance to the centre less the radius.
  EXPECT_NEAR(g.obstacle_clearance({0.0, 0.07}), 0.01, 1e-15);
  EXPECT_NEAR(g.obstacle_clearance({0.03, 0.09}), 0.05 - 0.01, 1e-15);
  EXPECT_NEAR(g.obstacle_clearance({0.0, 0.05}), -0.01, 1e-15);
}

TEST(Obstacle, SegmentIsHorizontalOfItsLengthAtItsHeight) {
  ObstacleDef o{ObstacleShape::segment, 0.0, 0.04, 0.06};
  const HopperGeometry g(HopperDef{}, o);
  const Wall w = g.walls(0.5)[HopperGeometry::obstacle_wall];
  EXPECT_EQ(w.a.x, -0.02);
  EXPECT_EQ(w.b.x, 0.02);
  EXPECT_EQ(w.a.y, 0.06);
  EXPECT_EQ(w.b.y, 0.06);
  EXPECT_EQ(w.radius, 0.0);
  EXPECT_NEAR(g.obstacle_clearance({0.0, 0.065}), 0.005, 1e-15);        // above its middle
  EXPECT_NEAR(g.obstacle_clearance({0.023, 0.064}), 0.005, 1e-15);      // beyond its end: 3-4-5
  EXPECT_EQ(HopperGeometry(HopperDef{}).obstacle_clearance({0.0, 0.06}), INFINITY);  // none
}

TEST(Obstacle, PourLeavesTheObstacleClear) {
  ObstacleDef o{ObstacleShape::disc, 0.03, 0.0, 0.08};
  const HopperGeometry g(HopperDef{}, o);
  const double reach = 1.7e-3;
  const auto with = pour_sites(g, reach, 3, 2000), without = pour_sites(HopperGeometry(HopperDef{}), reach, 3, 2000);
  ASSERT_EQ(with.size(), 2000u);
  for (const PourSite& s : with) EXPECT_GT(g.obstacle_clearance(s.position), reach);
  // Some sites of the pour without the obstacle lie on it; those are the ones left out.
  EXPECT_TRUE(std::any_of(without.begin(), without.end(),
                          [&](const PourSite& s) { return g.obstacle_clearance(s.position) < reach; }));
}

// A flat-bottomed silo with a disc above the orifice, filled, settled and discharged for
// 0.3 s: the bed rests on the disc (some sub-sphere touches it) and no sub-sphere
// presses into it by more than the contact bound 0.25 d_s (tests/test_end_to_end.cpp)
// at any of the checks, one every 200 steps.
TEST(Obstacle, ParticlesNeverOverlapTheDiscBeyondTheBound) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml",
                                  {"particles.count=150", "hopper.base_angle=0", "hopper.width=0.08",
                                   "hopper.height=0.25", "hopper.orifice=0.02", "obstacle.shape=\"disc\"",
                                   "obstacle.diameter=0.015", "obstacle.height=0.03", "output.frame_interval=0"});
  ASSERT_TRUE(lc.ok());
  omp_set_num_threads(1);
  const ResolvedCase& c = lc.resolved;
  RunState st = start_run(c);
  const Vec2 centre{0.0, 0.03};
  const double radius = 0.0075, d_s = c.def.subspheres.diameter;
  double max_overlap = -INFINITY;
  while (!st.done && !(st.result.t_open >= 0.0 && st.world.time > st.result.t_open + 0.3)) {
    advance_run(st, c, {}, 200);
    const SubSpheres& b = st.world.subs;
    for (size_t m = 0; m < b.size(); ++m)
      max_overlap = std::max(max_overlap, b.radius[m] + radius - std::hypot(b.x[m] - centre.x, b.y[m] - centre.y));
    ASSERT_LE(max_overlap, 0.25 * d_s) << "at t = " << st.world.time;
  }
  EXPECT_GE(st.result.t_open, 0.0) << "the orifice never opened";
  EXPECT_GT(st.result.discharged, 0);
  EXPECT_GT(max_overlap, 0.0) << "no particle ever touched the obstacle";
}

// A narrow hopper of 80 hexagons with refill on: the outlet passes its charge in about
// a quarter of a second.
ResolvedCase refilled_case() {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml",
                                  {"particles.count=80", "hopper.width=0.06", "hopper.orifice=0.02",
                                   "hopper.refill=true", "output.frame_interval=0"});
  EXPECT_TRUE(lc.ok());
  return lc.resolved;
}

// Every series row's bed (the particles in the world whose exit is not recorded) is the
// charge less the exits plus the reinsertions, through a run of twice as many exits as
// particles; the bed never empties, and the reinserted particles keep new identities.
TEST(Refill, BedPlusDischargedLessReinsertedIsTheCountAtEveryRow) {
  const ResolvedCase c = refilled_case();
  omp_set_num_threads(1);
  RunState st = start_run(c);
  int rows = 0;
  RunCallbacks cb;
  cb.series = [&](const SeriesRow& row) {
    ++rows;
    ASSERT_EQ(row.in_bed + row.discharged - row.reinserted, 80) << "at t = " << row.t;
    ASSERT_LE(row.reinserted, row.discharged);
  };
  while (!st.done && st.result.discharged < 160) advance_run(st, c, cb, 1000);
  EXPECT_FALSE(st.done) << st.result.stop_reason;
  EXPECT_GE(st.result.discharged, 160);
  EXPECT_GT(st.result.reinserted, 80);
  EXPECT_GT(rows, 50);
  std::vector<int32_t> ids = st.world.hosts.id;
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "two particles share an identity";
  EXPECT_GE(ids.back(), 80) << "no reinserted particle in the world";
}

// A refilled hopper of 80 discs whose bed sinks into the funnel: every reinserted particle
// starts clear of the inclined walls (centre at least its reach from them), however empty
// its column.
TEST(Refill, ReinsertedParticlesStartClearOfTheInclinedWalls) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_circle.toml",
                                  {"particles.count=80", "hopper.width=0.06", "hopper.orifice=0.02",
                                   "hopper.refill=true", "output.frame_interval=0"});
  ASSERT_TRUE(lc.ok()) << lc.errors.front().text();
  const ResolvedCase& c = lc.resolved;
  const HopperGeometry g(c.def.hopper);
  const auto walls = g.walls(0.0);
  omp_set_num_threads(1);
  RunState st = start_run(c);
  const Hosts& h = st.world.hosts;
  int checked = 0;
  while (!st.done && st.result.discharged < 240) {
    const int32_t next_id = st.result.inserted + st.result.reinserted;
    advance_run(st, c, {}, 20);
    for (size_t i = 0; i < h.size(); ++i) {
      if (h.id[i] < next_id) continue;  // reinserted within these 20 steps
      ++checked;
      for (int k : {HopperGeometry::left_bottom_wall, HopperGeometry::right_bottom_wall}) {
        const Vec2 p{h.x[i], h.y[i]};
        const Vec2 d = p - closest_point_on_segment(p, walls[k].a, walls[k].b);
        EXPECT_GE(std::hypot(d.x, d.y), h.reach[i]) << "particle " << h.id[i] << " starts in wall " << k;
      }
    }
  }
  EXPECT_FALSE(st.done) << st.result.stop_reason;
  EXPECT_GT(checked, 150);
}

// The flat silo of examples/silo_clogging.toml with a wide orifice (7 d_eq) passes its
// 150 discs four times over: every reinserted particle starts within two bounding
// diameters of the highest point of the bed at opening, so none falls far enough to
// strike the bed harder than the pour did.
TEST(Refill, ReinsertedParticlesStartJustAboveTheBed) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/silo_clogging.toml",
                                  {"hopper.orifice=0.02"});
  ASSERT_TRUE(lc.ok()) << lc.errors.front().text();
  const ResolvedCase& c = lc.resolved;
  omp_set_num_threads(1);
  RunState st = start_run(c);
  while (!st.done && st.result.t_open < 0.0) advance_run(st, c, {}, 100);
  const Hosts& h = st.world.hosts;
  double bed_top = 0.0;
  for (size_t i = 0; i < h.size(); ++i) bed_top = std::max(bed_top, h.y[i] + h.reach[i]);
  const double reach = c.decoration.max_reach;
  double highest = 0.0;
  while (!st.done && st.result.discharged < 600) {
    advance_run(st, c, {}, 200);
    for (size_t i = 0; i < h.size(); ++i) highest = std::max(highest, h.y[i] + h.reach[i]);
  }
  EXPECT_FALSE(st.done) << st.result.stop_reason;
  EXPECT_GE(st.result.reinserted, 450);
  EXPECT_LT(highest, bed_top + 4.0 * reach) << "reinserted particles stack up above the bed";
}

// A checkpoint taken while particles are being reinserted continues to the same bytes as
// the run it came from, and two threads reach the same state as one.
void expect_refill_checkpoint_continues(const ResolvedCase& c) {
  omp_set_num_threads(1);
  RunState st = start_run(c);
  while (!st.done && st.result.reinserted < 20) advance_run(st, c, {}, 1000);
  ASSERT_FALSE(st.done);
  const uint64_t fp = case_fingerprint(c);
  Checkpoint cp = decode_checkpoint(encode_checkpoint(fp, st, {}), fp);
  const int before = st.result.reinserted;
  advance_run(st, c, {}, 6000);
  omp_set_num_threads(2);
  advance_run(cp.state, c, {}, 6000);
  omp_set_num_threads(1);
  EXPECT_GT(st.result.reinserted, before) << "no reinsertion after the checkpoint";
  EXPECT_EQ(encode_checkpoint(fp, cp.state, {}), encode_checkpoint(fp, st, {}));
}

TEST(Refill, CheckpointContinuesBitForBitAndThreadsAgree) { expect_refill_checkpoint_continues(refilled_case()); }

// A narrow flat-bottomed silo (the bed of 80 stays above the floor, as refill needs) of
// the bidisperse discs of examples/hopper_bidisperse.toml (diameter ratio 1.4, 40 of each).
ResolvedCase refilled_mixture() {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_bidisperse.toml",
                                  {"particles.count=80", "hopper.width=0.06", "hopper.orifice=0.02",
                                   "hopper.base_angle=0", "hopper.refill=true", "output.frame_interval=0"});
  EXPECT_TRUE(lc.ok()) << (lc.errors.empty() ? "" : lc.errors.front().text());
  return lc.resolved;
}

// Refill puts back the particle that left: at every series row, per species, the particles
// in the bed (in the world, exit not recorded) plus the exits less the reinsertions (each
// reinserted particle seen by its new identity) is the species' count, through twice as
// many exits as particles; and each reinserted particle has the shape it left with.
TEST(Refill, MixtureKeepsEachSpeciesCountAtEveryRow) {
  const ResolvedCase c = refilled_mixture();
  omp_set_num_threads(1);
  RunState st = start_run(c);
  std::vector<int> reinserted(2, 0);
  std::vector<char> seen;
  int rows = 0;
  RunCallbacks cb;
  cb.series = [&](const SeriesRow& row) {
    ++rows;
    const World& w = st.world;
    std::vector<int> in_bed(2, 0);
    for (size_t i = 0; i < w.hosts.size(); ++i) {
      const int k = w.shapes[static_cast<size_t>(w.hosts.shape[i])].species;
      if (i >= st.counted.size() || !st.counted[i]) ++in_bed[static_cast<size_t>(k)];
      const int32_t id = w.hosts.id[i];
      if (id < 80) continue;
      seen.resize(std::max(seen.size(), static_cast<size_t>(id - 79)), 0);
      if (!seen[static_cast<size_t>(id - 80)]) ++reinserted[static_cast<size_t>(k)];
      seen[static_cast<size_t>(id - 80)] = 1;
    }
    ASSERT_EQ(reinserted[0] + reinserted[1], row.reinserted) << "at t = " << row.t;
    const std::vector<int> out = species_counts(st.result.exit_species, 2);
    for (size_t k = 0; k < 2; ++k)
      ASSERT_EQ(in_bed[k] + out[k] - reinserted[k], 40) << "species " << k << " at t = " << row.t;
  };
  while (!st.done && st.result.discharged < 160) advance_run(st, c, cb, 1000);
  EXPECT_FALSE(st.done) << st.result.stop_reason;
  EXPECT_GE(st.result.discharged, 160);
  EXPECT_GT(reinserted[0], 40);
  EXPECT_GT(reinserted[1], 40);
  EXPECT_GT(rows, 50);
}

// The same for a refilled mixture: the particles waiting to be put back keep their shapes.
TEST(Refill, MixtureCheckpointContinuesBitForBit) { expect_refill_checkpoint_continues(refilled_mixture()); }

}  // namespace

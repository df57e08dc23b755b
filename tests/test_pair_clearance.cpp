// The spheropolygon pairs' clearances (NeighborList::pair_clearance): a pair found apart is
// not collided again while its hosts' travel is less than its gap. A cache that changes no
// result: a run that uses it and one whose clearances are cleared before every step (each
// listed pair collided) must agree bit for bit, while the first does skip pairs.
#include <gtest/gtest.h>
#include <omp.h>

#include <string>
#include <vector>

#include "sipdem/io/case_file.hpp"
#include "sipdem/scenario/run.hpp"

namespace {

using namespace sipdem;

// The listed host pairs and host-wall pairs whose clearance exceeds their hosts' travel: the
// ones the next contact stage skips.
struct Skipped {
  int64_t pairs = 0, walls = 0;
};
Skipped skipped_pairs(const RunState& st) {
  const NeighborList& l = st.stepper.list;
  const Hosts& h = st.world.hosts;
  Skipped n;
  for (size_t hi = 0; hi < h.size(); ++hi) {
    const size_t si = static_cast<size_t>(h.sub_begin[hi]);
    for (int32_t k = l.row_begin[si]; k < l.row_begin[si + 1]; ++k) {
      const size_t hj = static_cast<size_t>(st.world.subs.host[static_cast<size_t>(l.partner[static_cast<size_t>(k)])]);
      n.pairs += l.host_travel[hi] + l.host_travel[hj] < l.pair_clearance[static_cast<size_t>(k)];
    }
    for (int32_t k = l.wall_begin[si]; k < l.wall_begin[si + 1]; ++k)
      n.walls += l.host_travel[hi] < l.wall_clearance[static_cast<size_t>(k)];
  }
  return n;
}

class PairClearance : public ::testing::TestWithParam<std::string> {};

// Filling, settling and the start of the discharge of a small hopper: poured hosts falling
// apart, a bed at rest, hosts leaving (regroups and rebuilds in between).
TEST_P(PairClearance, SkipsPairsAndChangesNoResult) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/" + GetParam(),
                                  {"particles.count=150", "particles.representation=spheropolygon",
                                   "hopper.orifice=0.03", "output.frame_interval=0"});
  ASSERT_TRUE(lc.ok());
  omp_set_num_threads(1);
  RunState cached = start_run(lc.resolved), full = start_run(lc.resolved);
  Skipped skipped;
  for (int k = 0; k < 600 && cached.result.discharged < 10; ++k) {
    advance_run(cached, lc.resolved, {}, 100);
    for (int s = 0; s < 100; ++s) {
      reset_clearances(full.stepper.neighbor, full.world.hosts.size(), full.stepper.list);
      advance_run(full, lc.resolved, {}, 1);
    }
    const Skipped now = skipped_pairs(cached);
    skipped.pairs += now.pairs;
    skipped.walls += now.walls;
  }
  EXPECT_GE(cached.result.discharged, 10) << "the run did not reach the discharge";
  EXPECT_GT(skipped.pairs, 0);
  EXPECT_GT(skipped.walls, 0);
  const Hosts &a = cached.world.hosts, &b = full.world.hosts;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cached.world.time, full.world.time);
  for (const auto field : {&Hosts::x, &Hosts::y, &Hosts::angle, &Hosts::vx, &Hosts::vy, &Hosts::omega})
    EXPECT_EQ(a.*field, b.*field);
}

// small_hopper.toml: hexagons (convex cores); hopper_cross.toml: crosses cut into convex pieces.
INSTANTIATE_TEST_SUITE_P(Shapes, PairClearance, ::testing::Values("small_hopper.toml", "hopper_cross.toml"));

}  // namespace

// Checkpoints at the library level: a state survives encode -> decode bit for bit and
// continues exactly as the original; a damaged, truncated, foreign or future file is
// refused with a message saying which; and the guard names a host with a blown-up state.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sipdem/integrate/siphpm.hpp"
#include "sipdem/io/byte_codec.hpp"
#include "sipdem/io/case_file.hpp"
#include "sipdem/io/checkpoint.hpp"
#include "sipdem/scenario/run.hpp"
#include "sipdem/scenario/state_guard.hpp"

namespace {

using namespace sipdem;

// A small hopper (40 hexagons) under the given model, with its state 300 steps in. One
// thread: the test is about bits, not speed, and parallel ctest jobs would contend.
struct Fixture {
  ResolvedCase c;
  RunState st;
};

Fixture small(const std::string& model) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml",
                                  {"particles.count=40", "subspheres.model=" + model, "output.frame_interval=0"});
  EXPECT_TRUE(lc.ok());
  omp_set_num_threads(1);
  Fixture f{lc.resolved, start_run(lc.resolved)};
  advance_run(f.st, f.c, {}, 300);
  return f;
}

void expect_refused(const std::string& bytes, uint64_t fingerprint, const std::string& phrase) {
  try {
    decode_checkpoint(bytes, fingerprint);
    ADD_FAILURE() << "accepted; expected a refusal mentioning \"" << phrase << "\"";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
  }
}

class CheckpointRoundTrip : public ::testing::TestWithParam<std::string> {};

// Decoding and re-encoding gives the same bytes, and the decoded state then runs 300
// steps (neighbour-list rebuilds included) to the same bytes as the original: nothing
// the trajectory needs is left out.
TEST_P(CheckpointRoundTrip, ContinuesBitForBit) {
  Fixture f = small(GetParam());
  const uint64_t fp = case_fingerprint(f.c);
  const std::vector<OutputMark> marks = {{"series.csv", 123}, {"discharge.csv", 45}};
  const std::string bytes = encode_checkpoint(fp, f.st, marks);
  Checkpoint cp = decode_checkpoint(bytes, fp);
  EXPECT_EQ(encode_checkpoint(fp, cp.state, cp.outputs), bytes);
  ASSERT_EQ(cp.outputs.size(), 2u);
  EXPECT_EQ(cp.outputs[0].name, "series.csv");
  EXPECT_EQ(cp.outputs[1].bytes, 45u);

  const int64_t builds = f.st.stepper.list.builds;
  advance_run(f.st, f.c, {}, 300);
  advance_run(cp.state, f.c, {}, 300);
  EXPECT_EQ(f.st.result.steps, 600);
  EXPECT_GT(f.st.stepper.list.builds, builds);
  EXPECT_EQ(encode_checkpoint(fp, cp.state, {}), encode_checkpoint(fp, f.st, {}));
}

INSTANTIATE_TEST_SUITE_P(Models, CheckpointRoundTrip, ::testing::Values("rigid", "siphpm"));

TEST(Checkpoint, RefusesDamagedFiles) {
  const Fixture f = small("rigid");
  const uint64_t fp = case_fingerprint(f.c);
  const std::string good = encode_checkpoint(fp, f.st, {});

  for (size_t at : {size_t{40}, good.size() / 2, good.size() - 2}) {  // one flipped bit in the payload or checksum
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    expect_refused(bad, fp, "checksum mismatch");
  }
  expect_refused(good.substr(0, good.size() - 1), fp, "truncated");
  expect_refused(good.substr(0, good.size() / 3), fp, "truncated");
  expect_refused(good.substr(0, 10), fp, "truncated");
  expect_refused("", fp, "not a sipdem checkpoint");
  expect_refused("key = 1\n", fp, "not a sipdem checkpoint");

  std::string future = good;
  future[8] = static_cast<char>(checkpoint_format_version + 1);  // the version field follows the magic
  expect_refused(future, fp, "format version");

  const LoadedCase other = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml",
                                     {"particles.count=40", "contact.friction=0.4", "output.frame_interval=0"});
  ASSERT_TRUE(other.ok());
  expect_refused(good, case_fingerprint(other.resolved), "another case");
}

// The fingerprint ignores what may change between a run and its resumption.
// An outline shape travels in the checkpoint with its vertices, and its case fingerprint
// follows them: the same cross with one vertex moved is another case.
TEST(Checkpoint, OutlineShapeRoundTripsWithItsVertices) {
  const std::string cross = std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_cross.toml";
  const LoadedCase lc = load_case(cross, {"particles.count=40", "output.frame_interval=0"});
  ASSERT_TRUE(lc.ok());
  omp_set_num_threads(1);
  RunState st = start_run(lc.resolved);
  advance_run(st, lc.resolved, {}, 200);
  const uint64_t fp = case_fingerprint(lc.resolved);
  const std::string bytes = encode_checkpoint(fp, st, {});
  const Checkpoint cp = decode_checkpoint(bytes, fp);
  EXPECT_EQ(encode_checkpoint(fp, cp.state, {}), bytes);
  ASSERT_EQ(cp.state.world.shapes.size(), 1u);
  const std::vector<Vec2>& got = cp.state.world.shapes[0].shape.outline;
  ASSERT_EQ(got.size(), 12u);
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].x, lc.resolved.shape.outline[k].x);
    EXPECT_EQ(got[k].y, lc.resolved.shape.outline[k].y);
  }
  LoadedCase moved = load_case(cross, {"particles.count=40", "output.frame_interval=0"});
  ASSERT_TRUE(moved.ok());
  moved.resolved.shape.outline[0].x *= 1.01;
  EXPECT_NE(case_fingerprint(moved.resolved), fp);
}

TEST(Checkpoint, FingerprintIgnoresThreadsDirAndIntervals) {
  const std::string path = std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml";
  const LoadedCase a = load_case(path);
  const LoadedCase b = load_case(path, {"simulation.threads=3", "output.dir=\"elsewhere\"",
                                        "output.checkpoint_interval=0.01", "output.checkpoint_wall_interval=5"});
  const LoadedCase c = load_case(path, {"hopper.orifice=0.03"});
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(case_fingerprint(a.resolved), case_fingerprint(b.resolved));
  EXPECT_NE(case_fingerprint(a.resolved), case_fingerprint(c.resolved));
}

// A payload whose index arrays point outside their arrays is refused, not followed.
TEST(Checkpoint, RefusesInconsistentState) {
  Fixture f = small("rigid");
  f.st.world.subs.host[5] = static_cast<int32_t>(f.st.world.hosts.size()) + 7;
  EXPECT_THROW(decode_checkpoint(encode_checkpoint(0, f.st, {}), 0), DecodeError);
  Fixture g = small("rigid");
  // Until the falling grains come within the skin of each other and the list has pairs.
  for (int k = 0; k < 40 && g.st.stepper.list.partner.empty(); ++k) advance_run(g.st, g.c, {}, 500);
  ASSERT_GT(g.st.stepper.list.partner.size(), 0u);
  g.st.stepper.list.partner.back() = static_cast<int32_t>(g.st.world.subs.size());
  EXPECT_THROW(decode_checkpoint(encode_checkpoint(0, g.st, {}), 0), DecodeError);
}

// A spheropolygon core is saved counter-clockwise; one turned round (clockwise), which the
// convex-piece split cannot take, is refused as corrupt rather than thrown out of the reader.
TEST(Checkpoint, RefusesAClockwiseSpheropolygonCore) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/small_hopper.toml",
                                  {"particles.count=20", "particles.representation=\"spheropolygon\"",
                                   "output.frame_interval=0"});
  ASSERT_TRUE(lc.ok());
  omp_set_num_threads(1);
  RunState st = start_run(lc.resolved);
  std::vector<Vec2>& core = st.world.shapes.at(0).spheropolygon.core;
  ASSERT_GE(core.size(), 3u);
  const std::string good = encode_checkpoint(0, st, {});
  EXPECT_EQ(encode_checkpoint(0, decode_checkpoint(good, 0).state, {}), good);
  std::reverse(core.begin(), core.end());
  expect_refused(encode_checkpoint(0, st, {}), 0, "not counter-clockwise");
}

// The run's counts are checked in 64 bits: counts near the int32 limit, whose sums overflow
// an int, are refused as counts that do not add up.
TEST(Checkpoint, RefusesCountsWhoseSumsOverflowAnInt) {
  Fixture f = small("rigid");
  const int32_t most = std::numeric_limits<int32_t>::max();
  f.st.result.inserted = f.st.result.discharged = f.st.result.reinserted = most;
  expect_refused(encode_checkpoint(0, f.st, {}), 0, "the counts do not add up");
}

// siphpm keeps each sub-sphere's touching count and perturbed flag in two bytes and stores
// them in four (format 6): a stored value outside int16 is refused, not cut short. The
// payload is changed between the header and the checksum, as the fuzzer feeds it, so
// that the checksum does not refuse it first.
TEST(Checkpoint, RefusesASubSphereCountOutsideTwoBytes) {
  Fixture f = small("siphpm");
  SubSpheres& b = f.st.world.subs;
  ASSERT_GE(b.touching.size(), 2u);
  b.touching[0] = 12345;  // two counts side by side, a pattern no other field holds
  b.touching[1] = -23456;
  const std::string file = encode_checkpoint(0, f.st, {});
  std::string payload =
      file.substr(checkpoint_header_size, file.size() - checkpoint_header_size - checkpoint_checksum_size);
  ByteWriter pattern;
  pattern.i32(12345);
  pattern.i32(-23456);
  const size_t at = payload.find(pattern.bytes());
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(payload.find(pattern.bytes(), at + 1), std::string::npos);
  ByteWriter beyond;
  beyond.i32(40000);
  payload.replace(at, 4, beyond.bytes());
  try {
    decode_checkpoint_payload(payload);
    ADD_FAILURE() << "accepted a count of 40000";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("holds 40000"), std::string::npos) << e.what();
  }
}

TEST(StateGuard, NamesTheHostAndTheCause) {
  Fixture f = small("rigid");
  EXPECT_NO_THROW(check_state(f.st.world, f.st.stepper.free.perturbed, 300, f.c));
  Hosts& h = f.st.world.hosts;
  h.vy[7] = std::numeric_limits<double>::quiet_NaN();
  try {
    check_state(f.st.world, f.st.stepper.free.perturbed, 300, f.c);
    ADD_FAILURE() << "a NaN velocity passed the guard";
  } catch (const NumericalFailure& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("host " + std::to_string(h.id[7]) + " "), std::string::npos) << m;
    EXPECT_NE(m.find("step 300"), std::string::npos) << m;
    EXPECT_NE(m.find("dt"), std::string::npos) << m;
    EXPECT_NE(m.find("stiffness"), std::string::npos) << m;
  }
  h.vy[7] = 0.0;
  h.vx[3] = 1e3;  // finite, but no grain falls that fast in a 0.65 m bin
  EXPECT_THROW(check_state(f.st.world, f.st.stepper.free.perturbed, 300, f.c), NumericalFailure);
  h.vx[3] = 0.0;
  EXPECT_NO_THROW(check_state(f.st.world, f.st.stepper.free.perturbed, 300, f.c));
  // Under siphpm a sub-sphere's own state is its deviation from the anchor.
  Fixture g = small("siphpm");
  const PerturbedSubSpheres& perturbed = g.st.stepper.free.perturbed;
  EXPECT_NO_THROW(check_state(g.st.world, perturbed, 300, g.c));
  // only a perturbed one has an offset of its own to go wrong
  g.st.world.subs.perturbed[11] = 1;
  index_perturbed_subspheres(g.st.world, g.st.stepper.siphpm, g.st.stepper.free.perturbed);
  g.st.world.subs.free_sub_state[11].dzeta_rate.x = std::numeric_limits<double>::infinity();
  EXPECT_THROW(check_state(g.st.world, perturbed, 300, g.c), NumericalFailure);
}

}  // namespace

// Contiguous host ranges of equal work (neighbor/work_split.hpp): the parts cover every
// host once and in order, each holds its share of the work to within one host's, without
// a work count they are of equal host count, and the shares follow the threads' speeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "sipdem/neighbor/work_split.hpp"

namespace sipdem {
namespace {

std::vector<int64_t> prefix_of(const std::vector<int64_t>& work) {
  std::vector<int64_t> p(work.size() + 1, 0);
  for (size_t i = 0; i < work.size(); ++i) p[i + 1] = p[i] + work[i];
  return p;
}

TEST(WorkSplit, PartsCoverEveryHostOnceInOrderWithTheirShareOfTheWork) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const long n = std::uniform_int_distribution<long>(1, 300)(rng);
    const int parts = std::uniform_int_distribution<int>(1, 9)(rng);
    // A bed of heavy hosts somewhere among light ones, as in a hopper.
    std::vector<int64_t> work(static_cast<size_t>(n));
    const long bed0 = std::uniform_int_distribution<long>(0, n - 1)(rng);
    const long bed1 = std::uniform_int_distribution<long>(bed0, n)(rng);
    for (long i = 0; i < n; ++i)
      work[static_cast<size_t>(i)] = (i >= bed0 && i < bed1) ? std::uniform_int_distribution<int64_t>(20, 60)(rng) : 2;
    const std::vector<int64_t> prefix = prefix_of(work);
    const int64_t heaviest = *std::max_element(work.begin(), work.end());
    long next = 0;
    for (int p = 0; p < parts; ++p) {
      const HostRange r = work_range(HostWork{prefix, {}}, n, p, parts);
      ASSERT_EQ(r.begin, next) << "trial " << trial << " part " << p;
      ASSERT_LE(r.begin, r.end);
      const int64_t share = prefix[static_cast<size_t>(r.end)] - prefix[static_cast<size_t>(r.begin)];
      EXPECT_LE(share, prefix.back() / parts + heaviest) << "trial " << trial << " part " << p;
      next = r.end;
    }
    EXPECT_EQ(next, n);
  }
}

TEST(WorkSplit, HeavyHostsAtLowIndicesGetAThreadOfTheirOwn) {
  // Ten hosts of work 10, then ninety of work 1: an equal host count would give the first
  // thread 140 of the 190.
  std::vector<int64_t> work(100, 1);
  std::fill(work.begin(), work.begin() + 10, 10);
  const std::vector<int64_t> prefix = prefix_of(work);
  const HostWork w{prefix, {}};
  const HostRange first = work_range(w, 100, 0, 2), second = work_range(w, 100, 1, 2);
  EXPECT_EQ(first.begin, 0);
  EXPECT_EQ(first.end, 10);
  EXPECT_EQ(second.begin, 10);
  EXPECT_EQ(second.end, 100);
}

TEST(WorkSplit, WithoutAWorkCountThePartsAreOfEqualHostCount) {
  for (const std::vector<int64_t>& prefix : {std::vector<int64_t>{}, std::vector<int64_t>(101, 0)}) {
    EXPECT_EQ(work_range(HostWork{prefix, {}}, 100, 0, 4).end, 25);
    EXPECT_EQ(work_range(HostWork{prefix, {}}, 100, 3, 4).begin, 75);
    EXPECT_EQ(work_range(HostWork{prefix, {}}, 100, 3, 4).end, 100);
  }
  // a prefix of another host count (a list not yet rebuilt) is not used
  EXPECT_EQ(work_range(HostWork{prefix_of(std::vector<int64_t>(50, 1)), {}}, 100, 1, 2).begin, 50);
  EXPECT_EQ(work_range(HostWork{prefix_of(std::vector<int64_t>(50, 1)), {}}, 100, 1, 2).end, 100);
}

// Times of a pass in which thread 0 took `slower` times as long per unit of work as
// thread 1, for the split the shares give now.
PassTimes times_of(const HostWork& work, long n, double slower, HostPass pass) {
  PassTimes t;
  t.threads = 2;
  t.seconds.assign(2, 0.0);
  for (int k = 0; k < 2; ++k) {
    const HostRange r = work_range(work, n, k, 2, pass);
    const auto& p = work.prefix;
    const double units = static_cast<double>(p[static_cast<size_t>(r.end)] - p[static_cast<size_t>(r.begin)]);
    t.seconds[static_cast<size_t>(k)] = units * (k == 0 ? slower : 1.0) * 1e-9;
  }
  return t;
}

// A thread twice as slow ends with a third of the work, within a host's; the other
// pass's split is its own; a pass with a thread that measured nothing moves nothing.
TEST(WorkSplit, SharesFollowTheThreadsMeasuredSpeeds) {
  HostWork work{prefix_of(std::vector<int64_t>(300, 4)), {}};
  for (int pass = 0; pass < 100; ++pass)
    work.adapt(HostPass::contact, times_of(work, 300, 2.0, HostPass::contact), 300);
  const HostRange slow = work_range(work, 300, 0, 2, HostPass::contact);
  EXPECT_EQ(slow.begin, 0);
  EXPECT_NEAR(static_cast<double>(slow.end), 100.0, 1.0);
  EXPECT_EQ(work_range(work, 300, 1, 2, HostPass::contact).end, 300);
  EXPECT_EQ(work_range(work, 300, 0, 2, HostPass::gather).end, 150) << "the gather keeps equal shares";
  const std::vector<double> before = work.share[0];
  PassTimes stalled = times_of(work, 300, 2.0, HostPass::contact);
  stalled.seconds[1] = 0.0;
  work.adapt(HostPass::contact, stalled, 300);
  EXPECT_EQ(work.share[0], before);
  PassTimes one;
  one.threads = 1;
  work.adapt(HostPass::contact, one, 300);
  EXPECT_TRUE(work.share[0].empty()) << "one thread: no shares";
}

TEST(WorkSplit, OutsideAParallelRegionTheThreadTakesEveryHost) {
  const HostRange all = thread_work_range(HostWork{prefix_of(std::vector<int64_t>(7, 3)), {}}, 7);
  EXPECT_EQ(all.begin, 0);
  EXPECT_EQ(all.end, 7);
}

}  // namespace
}  // namespace sipdem

// Contiguous host ranges of equal work (neighbor/work_split.hpp): the parts cover every
// host once and in order, each holds its share of the work to within one host's, and
// without a work count they are of equal host count.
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
      const HostRange r = work_range(prefix, n, p, parts);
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
  const HostRange first = work_range(prefix, 100, 0, 2), second = work_range(prefix, 100, 1, 2);
  EXPECT_EQ(first.begin, 0);
  EXPECT_EQ(first.end, 10);
  EXPECT_EQ(second.begin, 10);
  EXPECT_EQ(second.end, 100);
}

TEST(WorkSplit, WithoutAWorkCountThePartsAreOfEqualHostCount) {
  for (const std::vector<int64_t>& prefix : {std::vector<int64_t>{}, std::vector<int64_t>(101, 0)}) {
    EXPECT_EQ(work_range(prefix, 100, 0, 4).end, 25);
    EXPECT_EQ(work_range(prefix, 100, 3, 4).begin, 75);
    EXPECT_EQ(work_range(prefix, 100, 3, 4).end, 100);
  }
  // a prefix of another host count (a list not yet rebuilt) is not used
  EXPECT_EQ(work_range(prefix_of(std::vector<int64_t>(50, 1)), 100, 1, 2).begin, 50);
  EXPECT_EQ(work_range(prefix_of(std::vector<int64_t>(50, 1)), 100, 1, 2).end, 100);
}

TEST(WorkSplit, OutsideAParallelRegionTheThreadTakesEveryHost) {
  const HostRange all = thread_work_range(prefix_of(std::vector<int64_t>(7, 3)), 7);
  EXPECT_EQ(all.begin, 0);
  EXPECT_EQ(all.end, 7);
}

}  // namespace
}  // namespace sipdem

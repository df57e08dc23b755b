// The hosts' cos and sin (world.hpp: host_rotation): within two ulps of libm at any angle, and
// the same bits from the per-host cache as from the function, whatever host the cache was filled for.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "sipdem/world/world.hpp"

namespace {

using namespace sipdem;

constexpr double kTwoUlpsOfOne = 2.0 * 2.220446049250313e-16;

TEST(HostRotation, WithinTwoUlpsOfLibm) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-2000.0, 2000.0), near_anchor(-1.0 / 256.0, 1.0 / 256.0);
  std::vector<double> angles = {0.0, -0.0, 1e-300, -1e-12, 1.0 / 256.0, -1.0 / 256.0, 3.0 / 256.0, M_PI, -M_PI_2};
  for (int k = 0; k < 200000; ++k) angles.push_back(wide(rng));
  for (int k = 0; k < 20000; ++k) angles.push_back(std::round(wide(rng) * 128.0) / 128.0 + near_anchor(rng));
  double worst = 0.0;
  for (double a : angles) {
    const Rotation r = host_rotation(a);
    worst = std::max({worst, std::abs(r.cos - std::cos(a)), std::abs(r.sin - std::sin(a))});
    EXPECT_NEAR(r.cos * r.cos + r.sin * r.sin, 1.0, 2.0 * kTwoUlpsOfOne) << a;
  }
  EXPECT_LE(worst, kTwoUlpsOfOne);
}

// A host's cached anchor is read by whichever host sits at its index after a re-sort: the cos
// and sin stay host_rotation's, bit for bit.
TEST(HostRotation, CachedAnchorsGiveTheFunctionsBits) {
  Hosts h;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-40.0, 40.0);
  for (int i = 0; i < 500; ++i) {
    h.x.push_back(0.0);
    h.angle.push_back(i % 5 == 0 ? angle(rng) : std::round(angle(rng)) / 128.0);
  }
  HostRotations rot;
  for (int pass = 0; pass < 4; ++pass) {
    compute_host_rotations(h, rot);
    for (size_t i = 0; i < h.size(); ++i) {
      const Rotation r = host_rotation(h.angle[i]);
      ASSERT_EQ(rot.cos[i], r.cos) << "pass " << pass << " host " << i;
      ASSERT_EQ(rot.sin[i], r.sin) << "pass " << pass << " host " << i;
    }
    std::shuffle(h.angle.begin(), h.angle.end(), rng);  // a re-sort: other hosts at each index
    for (double& a : h.angle) a += 1e-3;                // and a few steps' turn
    if (pass == 2) {
      h.x.resize(300);
      h.angle.resize(300);  // a removal
    }
  }
}

}  // namespace

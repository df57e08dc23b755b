#include "sipdem/scenario/pour.hpp"

#include <cmath>
#include <numbers>

namespace sipdem {

uint64_t SplitMix64::next() {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::vector<PourSite> pour_sites(const HopperGeometry& g, double reach, uint64_t seed, int max_count) {
  std::vector<PourSite> sites;
  SplitMix64 rng{seed};
  const double spacing = 1.1 * 2.0 * reach;
  const double jitter = 0.5 * (spacing - 2.0 * reach);  // keeps neighbours apart
  const double wall_gap = 1.05 * reach;
  for (double y = reach + jitter + 0.05 * reach; y + reach + jitter <= g.height; y += spacing) {
    // Narrowest interior over the host's vertical extent; an inclined wall is at
    // horizontal distance gap / sin(alpha) for a normal distance gap.
    double half = 0.5 * g.interior_width(y - reach - jitter);
    half -= (y - reach - jitter < g.y_shoulder) ? wall_gap / std::sin(g.alpha) : wall_gap;
    half -= jitter;
    if (half < 0.0) continue;
    const int n = static_cast<int>(std::floor(2.0 * half / spacing)) + 1;
    const double x0 = -0.5 * (n - 1) * spacing;
    for (int k = 0; k < n; ++k) {
      if (max_count >= 0 && static_cast<int>(sites.size()) >= max_count) return sites;
      const double dx = (2.0 * rng.uniform() - 1.0) * jitter;
      const double dy = (2.0 * rng.uniform() - 1.0) * jitter;
      const double angle = 2.0 * std::numbers::pi * rng.uniform();
      const Vec2 p{x0 + k * spacing + dx, y + dy};
      if (g.obstacle_clearance(p) < wall_gap) continue;  // the site overlaps the obstacle
      sites.push_back({p, angle});
    }
  }
  return sites;
}

}  // namespace sipdem

#include "sipdem/scenario/arch.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "sipdem/measure/contact_network.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"

namespace sipdem {

std::vector<ArchGrain> find_arch(const World& w, const Stepper& s) {
  const ContactStage stage = contact_stage_now(w, s);
  const World& cw = stage.world;
  const Hosts& h = cw.hosts;
  const size_t n = h.size();
  std::vector<std::vector<int32_t>> links(n);
  for (const auto& [a, b] : host_contacts(cw.subs, touching_pairs(stage.stepper.list, stage.stepper.pair_forces))) {
    links[static_cast<size_t>(a)].push_back(b);
    links[static_cast<size_t>(b)].push_back(a);
  }
  const Wall& left = cw.walls[HopperGeometry::left_bottom_wall];
  const Wall& right = cw.walls[HopperGeometry::right_bottom_wall];
  const Representation rep = s.representation;
  // Dijkstra from every host on the left wall at once; ties go to the lower index.
  using Entry = std::pair<double, int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int32_t> prev(n, -1);
  for (size_t i = 0; i < n; ++i)
    if (touches_wall(cw, i, left, rep)) {
      dist[i] = 0.0;
      queue.push({0.0, static_cast<int32_t>(i)});
    }
  int32_t end = -1;
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    const size_t ui = static_cast<size_t>(i);
    if (d > dist[ui]) continue;
    if (touches_wall(cw, ui, right, rep)) {
      end = i;
      break;
    }
    for (int32_t j : links[ui]) {
      const size_t uj = static_cast<size_t>(j);
      const double dj = d + std::hypot(h.x[uj] - h.x[ui], h.y[uj] - h.y[ui]);
      if (dj < dist[uj]) {
        dist[uj] = dj;
        prev[uj] = i;
        queue.push({dj, j});
      }
    }
  }
  std::vector<ArchGrain> arch;
  for (int32_t i = end; i >= 0; i = prev[static_cast<size_t>(i)]) {
    const size_t ui = static_cast<size_t>(i);
    arch.push_back({h.id[ui], h.x[ui], h.y[ui], h.angle[ui]});
  }
  std::reverse(arch.begin(), arch.end());
  return arch;
}

ArchMeasures arch_measures(const std::vector<ArchGrain>& arch) {
  ArchMeasures m;
  m.size = static_cast<int>(arch.size());
  if (arch.empty()) return m;
  m.span = arch.back().x - arch.front().x;
  double top = arch.front().y;
  for (const ArchGrain& g : arch) top = std::max(top, g.y);
  m.height = top;
  return m;
}

}  // namespace sipdem

#include "sipdem/measure/contact_network.hpp"

#include <algorithm>
#include <cmath>

#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/neighbor/neighbor_list.hpp"

namespace sipdem {

ContactStage contact_stage_now(const World& w, const Stepper& s) {
  ContactStage c{w, s};
  prepare(c.world, c.stepper);
  return c;
}

std::vector<TouchingPair> touching_pairs(const NeighborList& list, const PairForces& pf) {
  std::vector<TouchingPair> out;
  for (size_t i = 0; i + 1 < list.row_begin.size(); ++i)
    for (int32_t k = list.row_begin[i]; k < list.row_begin[i + 1]; ++k)
      if (pf.active[static_cast<size_t>(k)]) out.push_back({static_cast<int32_t>(i), list.partner[static_cast<size_t>(k)], k});
  return out;
}

std::vector<std::pair<int32_t, int32_t>> host_contacts(const SubSpheres& subs, const std::vector<TouchingPair>& pairs) {
  std::vector<std::pair<int32_t, int32_t>> out;
  for (const TouchingPair& p : pairs) {
    const int32_t a = subs.host[static_cast<size_t>(p.i)], b = subs.host[static_cast<size_t>(p.j)];
    if (a != b) out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool touches_wall(const World& w, size_t i, const Wall& wall, Representation rep) {
  const Hosts& h = w.hosts;
  if (rep == Representation::spheropolygon) {
    const Spheropolygon& sp = w.shapes[static_cast<size_t>(h.shape[i])].spheropolygon;
    const Rotation r = host_rotation(h.angle[i]);
    const double c = r.cos, s = r.sin;
    const bool disc = wall.a.x == wall.b.x && wall.a.y == wall.b.y;
    const Vec2 segment[2] = {wall.a, wall.b};
    Vec2 core[kMaxCoreVertices];
    for (size_t q = 0; q < sp.piece_count(); ++q) {  // any piece of a concave core
      const int n = world_piece(sp, q, Vec2{h.x[i], h.y[i]}, c, s, core);
      if (collide_spheropolygons(core, n, sp.rounding, segment, disc ? 1 : 2, wall.radius).count > 0) return true;
    }
    return false;
  }
  for (int32_t m = h.sub_begin[i]; m < h.sub_begin[i] + h.sub_count[i]; ++m) {
    const Vec2 p{w.subs.x[static_cast<size_t>(m)], w.subs.y[static_cast<size_t>(m)]};
    const Vec2 d = p - closest_point_on_segment(p, wall.a, wall.b);
    if (std::sqrt(dot(d, d)) < w.subs.radius[static_cast<size_t>(m)] + wall.radius) return true;
  }
  return false;
}

}  // namespace sipdem

#pragma once
// Spatial re-sorting of hosts: a host's neighbours in space should be its neighbours in
// memory, so the contact stage and the gather walk the sub-sphere arrays nearly in
// order instead of jumping across them. Hosts poured in rows start out well ordered,
// but a discharge mixes them as they funnel into the orifice.
#include <cstdint>
#include <vector>

#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// The hosts not flagged in `drop` (empty: keep all), in Morton (Z-curve) order of the
// cells of side `cell` over the box of `s` that hold their centroids; hosts of one cell
// by index. Pass the result to reorder_hosts. The order depends only on the positions,
// so a sorted run is as deterministic as an unsorted one.
std::vector<int32_t> spatial_order(const Hosts& h, const NeighborSettings& s, double cell,
                                   const std::vector<char>& drop = {});

}  // namespace sipdem

#pragma once
// Coordination number: for each host, the number of other hosts it touches, where two
// hosts touch when any sub-sphere of one overlaps any sub-sphere of the other
// (|x_m - x_n| < r_m + r_n). Walls are not counted.
#include <cstdint>
#include <vector>

#include "sipdem/world/world.hpp"

namespace sipdem {

// One entry per host of the world. Host pairs are found with a cell list of the
// centroids (cell = twice the largest reach), so the cost is linear in the host count.
std::vector<int32_t> coordination_numbers(const World& w);

}  // namespace sipdem

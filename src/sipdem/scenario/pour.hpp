#pragma once
// Filling the hopper: a loose lattice of sites inside the bin (spacing 1.1 times the
// host's bounding diameter, so no two hosts touch at insertion), small random offsets
// and random orientations, placed from the plug upward (sites on the obstacle left out). Inserting the whole charge at
// once, close to the bed, avoids the impact speeds of a pour from height (they would
// exceed the overlap budget); a drag during filling takes the fall energy out.
#include <cstdint>
#include <vector>

#include "sipdem/geometry/vec2.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"

namespace sipdem {

struct PourSite {
  Vec2 position;
  double angle;
};

// Sites of the lattice from the bottom up, at most max_count of them (all if -1).
std::vector<PourSite> pour_sites(const HopperGeometry& g, double reach, uint64_t seed, int max_count = -1);

// SplitMix64: a small, fully specified generator, so the same seed gives the same pour
// on every platform and standard library.
struct SplitMix64 {
  uint64_t state;
  uint64_t next();
  double uniform();  // [0, 1)
};

}  // namespace sipdem

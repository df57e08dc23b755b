#pragma once
// The contact network at the current configuration: which listed pairs touch, and which
// hosts touch which and which walls. The last step's pair forces may belong to a list
// renumbered since (a regroup), so the network comes from a contact stage of its own, on
// a copy of the state.
#include <cstdint>
#include <utility>
#include <vector>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// A copy of the state with its neighbour list built and its forces computed (prepare).
struct ContactStage {
  World world;
  Stepper stepper;
};
ContactStage contact_stage_now(const World& w, const Stepper& s);

// A listed pair that touched with a non-zero force: its sub-spheres (under the
// spheropolygon representation the hosts' proxies, so the pair is a host pair) and its
// slot in the pair forces, the reaction on j.
struct TouchingPair {
  int32_t i, j;
  int32_t slot;
};
std::vector<TouchingPair> touching_pairs(const NeighborList& list, const PairForces& pf);

// The host pairs (a < b) that touch through at least one touching pair, each once,
// ascending.
std::vector<std::pair<int32_t, int32_t>> host_contacts(const SubSpheres& subs, const std::vector<TouchingPair>& pairs);

// Whether host i touches the wall: a sub-sphere closer to it than their radii, or under
// the spheropolygon representation the core closer than the rounding and the wall's radius.
bool touches_wall(const World& w, size_t i, const Wall& wall, Representation rep);

}  // namespace sipdem

#pragma once
// The arch that clogs the orifice, found from the contact network (docs/model.md): the
// chain of touching hosts from one touching the left bottom wall (the incline, or the
// floor of a flat-bottomed silo, that ends at the orifice's left edge) to one touching
// the right, of least total length between consecutive centroids. Any chain between the
// two walls crosses the orifice; the shortest is the one closest to it. Contacts with
// the obstacle are not links of the chain.
#include <optional>
#include <vector>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {

// The chain at the current configuration, left end first; empty when none spans the
// orifice. Works under every representation: the contacts are those of a contact stage
// on a copy of the state (measure/contact_network.hpp).
std::vector<ArchGrain> find_arch(const World& w, const Stepper& s);

// What avalanches.csv reports of an arch: its grains, the horizontal distance between
// its end grains' centroids, and the height of its highest centroid above the orifice
// plane (none for an empty arch).
struct ArchMeasures {
  int size = 0;
  std::optional<double> span, height;  // m
};
ArchMeasures arch_measures(const std::vector<ArchGrain>& arch);

}  // namespace sipdem

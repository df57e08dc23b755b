#pragma once
// The true outline of each host in the world frame, X_i + R(phi_i) v, as used by the
// field measures, the VTK frames and the snapshots. A circle is drawn as a regular
// 32-gon of the same area, so the area the fields integrate is the particle's area.
#include <vector>

#include "sipdem/geometry/vec2.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

inline constexpr int circle_outline_sides = 32;

// The area a particle occupies in the solid-fraction and voidage measures: its nominal
// area A, or its cover's envelope area A_env (geometry/cover.hpp). On the envelope basis
// the outline is the nominal one scaled about the centroid to area A_env, which spreads
// A_env over space like the particle's polygon (the rounded envelope itself is not clipped).
enum class AreaBasis { nominal, envelope };

// Body-frame vertices (counter-clockwise) of each entry of World::shapes.
std::vector<std::vector<Vec2>> shape_outlines(const World& w, AreaBasis basis = AreaBasis::nominal);

// Per entry of `body`: the largest distance of a vertex from the centroid (an outline may
// stand beyond the cover's reach, as a circle's 32-gon does).
std::vector<double> outline_extents(const std::vector<std::vector<Vec2>>& body);

// Appends the world-frame vertices of host i (counter-clockwise) to `out`.
void host_outline(const World& w, const std::vector<std::vector<Vec2>>& body, size_t i, std::vector<Vec2>& out);

// Hosts whose centroid is at or above y_floor: the bed (hosts below the exit line have
// left and are only waiting for removal).
std::vector<size_t> hosts_above(const Hosts& h, double y_floor);

}  // namespace sipdem

#pragma once
// The contact stage of the spheropolygon representation. Each host is its core dilated by
// its rounding (geometry/spheropolygon.hpp) and carries one proxy sub-sphere at its
// centroid whose radius is the reach, so the neighbour list's pairs are host pairs and
// host-wall pairs. For each listed pair the world-frame cores are collided and each
// point of the manifold receives the law of eq. 1-3 (contact_law.hpp), with the slip
// velocity of the hosts' rigid motion at the point and damping per host pair: each of
// the n contacts of a pair has eta = 2 zeta sqrt(k_n m_eff) / sqrt(n), so the host
// contact has the configured restitution whether it is a corner (n = 1) or a face (2).
//
// As in the sub-sphere stage, the thread that owns host i adds the forces to i's sums and
// writes the reactions on its partner j into the pair's slot, which the gather adds in
// list order: the result is the same bit for bit for any thread count.
//
// A pair's manifold is found with A the host of the smaller id (stable across removals
// and re-sorts), so its feature keys and springs (ManifoldHistory, neighbor_list.hpp)
// keep their meaning whatever the hosts' order in memory. A wall is B: a two-vertex core
// of rounding 0.
//
// A concave host is several convex pieces on one rigid body. Its contact with another host
// or a wall is every pair of pieces whose bounding discs overlap, each its own manifold, the
// forces summed on the hosts with levers about their centroids, damped as one host contact
// of all their points; springs in PieceHistory records. The diagonals between a host's
// pieces are not its surface, so each point is kept only as a contact of the core's outline
// (outline_contact): a manifold on a diagonal, or a vertex contact whose normal is not one
// the outline has at that vertex, is a ghost that the neighbouring piece's real side
// carries; a vertex two pieces share gives its contact through one of them.
#include <cstdint>
#include <vector>

#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// The pieces as the collision takes them. They point into WorldCores' vertex and normal arrays,
// so a copy starts empty (and place_cores lays the copy out anew).
struct PlacedPieces : std::vector<PlacedCore> {
  PlacedPieces() = default;
  PlacedPieces(const PlacedPieces&) : std::vector<PlacedCore>() {}
  PlacedPieces& operator=(const PlacedPieces&) {
    clear();
    return *this;
  }
  PlacedPieces(PlacedPieces&&) = default;
  PlacedPieces& operator=(PlacedPieces&&) = default;
};

// Every host's convex pieces in the world frame at the current poses (a convex core is one
// piece): host i's pieces are piece_begin[i] .. piece_begin[i + 1] - 1, piece p's vertices
// vertex[begin[p]] .. vertex[begin[p + 1] - 1], counter-clockwise.
struct WorldCores {
  std::vector<int32_t> layout_shape; // n_host: the host shapes that piece_begin .. reach were laid out for
  std::vector<int32_t> piece_begin;  // n_host + 1
  std::vector<int32_t> begin;        // n_piece + 1
  std::vector<Vec2> vertex;          // m
  std::vector<Vec2> normal;          // m: the outward unit normal of the edge from each vertex (none for a disc)
  PlacedPieces placed;               // per piece
  std::vector<Vec2> centre;          // per piece: its bounding disc's centre, m
  std::vector<double> reach;         // per piece: its bounding disc's radius (rounding included), m
  // Where some host has several pieces (else empty), per vertex: kOutlineSide if the edge
  // from it is a side of the core's outline, kOwnedVertex if the piece is the vertex's
  // owner (Spheropolygon::vertex_owner), and the world normals of the outline's sides
  // arriving at and leaving the vertex.
  std::vector<uint8_t> outline;
  std::vector<Vec2> side_in, side_out;
};
inline constexpr uint8_t kOutlineSide = 1, kOwnedVertex = 2;

// Piece p as the collision takes it.
inline const PlacedCore& placed_piece(const WorldCores& c, size_t p) { return c.placed[p]; }

// Whether manifold point feature `feature` of piece p (side A of the manifold if on_a) is a
// contact of the host's core outline, `outward` the piece's outward normal there: a
// reference edge must be an outline side; a vertex contact (vertex-vertex, or an incident
// point at the vertex) whose normal lies strictly inside the outline's normal cone at a
// convex vertex is kept by the vertex's owner only; any other point at a vertex only if it
// came through an incident edge that is an outline side (the edge of the piece at that
// vertex whose normal is nearer `outward`).
bool outline_contact(const WorldCores& c, size_t p, bool on_a, int32_t feature, Vec2 outward);

// A manifold between piece pa of A and piece pb of B (indices within their hosts).
struct PieceManifold {
  int32_t pa, pb;
  Manifold m;
};

// The contact of hosts a (side A) and b at the placed cores: the manifolds of their piece
// pairs whose bounding discs overlap, each with only its points of the outlines
// (outline_contact), into `found` (those with points); returns the points in all. With no
// point, `gap` (if given) takes a lower bound of the hosts' distance (Manifold::gap; else 0).
int host_manifolds(const WorldCores& c, size_t a, size_t b, std::vector<PieceManifold>& found, double* gap = nullptr);

// Places every host's core at X_i + R(phi_i) v and turns its edge normals by R(phi_i) (`rot`
// the rotations of the current angles), with each piece's PlacedCore. Where the pieces and
// vertices lie is laid out anew only when the host shapes have changed.
void place_cores(const World& w, const HostRotations& rot, WorldCores& out);

// Computes the contact forces of every listed host pair and host-wall pair at the
// current poses (cores placed by place_cores) and sums the right-hand sides of eq. 5-6
// into hosts.fx, fy, torque, with M g, `drag` and the closing half kick as
// compute_contact_forces does.
// The counts of the returned stats are manifold points.
ContactStats compute_spheropolygon_forces(World& w, NeighborList& list, const WorldCores& cores,
                                          const ContactModel& model, double dt, double drag, double closing_half_dt,
                                          PairForces& out);

}  // namespace sipdem

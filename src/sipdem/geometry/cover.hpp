#pragma once
// The geometry of a host's sub-sphere cover as a neighbour meets it: its envelope, the
// exact area inside the union of its discs, the spacing of neighbouring sub-spheres and
// the groove between them.
//
// The centres form a closed chain c_0 .. c_{n-1} (a polygon's or a ring's decoration) of
// equal radius r = d_s/2. The envelope is the centre polygon dilated by r, rounded corners
// included: A_env = A_c + P_c r + pi r^2 (Steiner) for a convex chain; at a reflex centre
// of turn -t the strips of its two sides overlap in a kite, and A_env loses
// r^2 (tan(t/2) - t/2) (simple_polygon.hpp's outline_dilated_area). The union of the discs
// (the hole inside the chain filled, since neighbours overlap when the spacing is <= d_s)
// is the envelope less one scallop per pair of neighbours at spacing s <= 2r: the part of
// the s x r strip outside both discs,
//   a(s) = 2 [ r h - (h/2) sqrt(r^2 - h^2) - (r^2/2) asin(h/r) ],  h = s/2.
// This is exact while each strip is reached by its two end discs only (true for regular
// covers whose centre polygon is wider than d_s; tests check it against a fine grid). At
// a reflex centre the part of the kite outside its disc lies in both neighbouring strips'
// scallops and back in the envelope's kite term, so the union is the convex Steiner area
// less the scallops there too, while the neighbours' discs do not reach into the kite.
//
// Groove: a sub-sphere of the same diameter d resting on two neighbours at spacing s sits
// on their bisector at distance d from both, so each contact normal is tilted from the
// groove's normal by asin(s / (2d)), and it sinks d - sqrt(d^2 - s^2/4) below the crest.
//
// A circle covered by one disc has A_env = union = pi R^2, no spacing and no groove.
#include "sipdem/geometry/decoration.hpp"

namespace sipdem {

struct CoverGeometry {
  double envelope_area = 0.0;                 // A_env, m^2
  double envelope_equivalent_diameter = 0.0;  // sqrt(4 A_env / pi), m
  double union_area = 0.0;                    // exact area inside the union of the discs, m^2
  int per_side = 0;                           // sub-spheres on one side, vertices included (0: one disc)
  double spacing_over_ds = 0.0;               // largest centre spacing of neighbours / d_s
  double groove_angle = 0.0;                  // asin(s / (2 d_s)) of the largest spacing, rad
  double groove_depth_over_ds = 0.0;          // 1 - sqrt(1 - (s / (2 d_s))^2)
};

CoverGeometry cover_geometry(const Decoration& d);

// The scallop a(s) above, m^2: the part of the s x r strip between two discs of radius r
// whose centres are s <= 2r apart that neither covers.
double scallop_area(double spacing, double radius);

}  // namespace sipdem

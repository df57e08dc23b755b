// Coarse-grained fields and coordination numbers against exact values: polygon clipping,
// solid fraction of known arrangements, mass-weighted velocity and granular temperature.
#include <gtest/gtest.h>

#include <cmath>

#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/measure/coordination.hpp"
#include "sipdem/measure/fields.hpp"
#include "sipdem/measure/outline.hpp"

namespace sipdem {
namespace {

constexpr double kCell = 0.01;   // m
constexpr double kTol = 1e-9;    // on fractions of a cell

World world_of(int sides, double area, double d_s = 5e-4) {
  World w;
  HostShape hs;
  hs.shape = {sides, area};
  hs.decoration = decorate(hs.shape, d_s, Placement::on_border);
  hs.mass = 2500.0 * area * 2.877e-3;
  hs.inertia = hs.mass * shape_properties(hs.shape).polar_moment_per_area;
  w.shapes.push_back(hs);
  return w;
}

Grid grid(int nx, int ny) { return Grid{{0.0, 0.0}, kCell, nx, ny}; }

std::vector<size_t> all_hosts(const World& w) { return hosts_above(w.hosts, -1e9); }

TEST(ClippedArea, TriangleAgainstUnitSquares) {
  const std::vector<Vec2> tri = {{0, 0}, {2, 0}, {0, 2}};
  EXPECT_NEAR(clipped_area(tri, {0, 0}, {1, 1}), 1.0, 1e-12);   // wholly inside the triangle
  EXPECT_NEAR(clipped_area(tri, {1, 0}, {2, 1}), 0.5, 1e-12);   // cut by the hypotenuse
  EXPECT_NEAR(clipped_area(tri, {1, 1}, {2, 2}), 0.0, 1e-12);   // touches at a corner only
  EXPECT_NEAR(clipped_area(tri, {-5, -5}, {5, 5}), 2.0, 1e-12);  // box holds it all
  // Orientation does not matter.
  const std::vector<Vec2> cw = {{0, 2}, {2, 0}, {0, 0}};
  EXPECT_NEAR(clipped_area(cw, {1, 0}, {2, 1}), 0.5, 1e-12);
}

TEST(Fields, SquareLatticeFillingItsCellsIsSolid) {
  // 4 x 3 squares of side kCell, axis aligned (angle 0 rests on a side), one per cell.
  World w = world_of(4, kCell * kCell);
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 4; ++ix) add_host(w, 0, {(ix + 0.5) * kCell, (iy + 0.5) * kCell}, 0.0, 0);
  const Fields f = coarse_grain(w, all_hosts(w), grid(5, 4));  // one empty row and column around
  for (int iy = 0; iy < 4; ++iy)
    for (int ix = 0; ix < 5; ++ix) {
      const double expected = (ix < 4 && iy < 3) ? 1.0 : 0.0;
      EXPECT_NEAR(f.solid_fraction[static_cast<size_t>(iy * 5 + ix)], expected, kTol) << ix << "," << iy;
    }
}

TEST(Fields, OffsetSquareSplitsAsTheProductOfItsOverlaps) {
  // A square of side kCell with its lower-left corner at (0.3, 0.6) cells: the four cells
  // it covers get (0.7 x 0.4), (0.3 x 0.4), (0.7 x 0.6), (0.3 x 0.6) of a cell.
  World w = world_of(4, kCell * kCell);
  add_host(w, 0, {0.8 * kCell, 1.1 * kCell}, 0.0, 0);
  const Fields f = coarse_grain(w, all_hosts(w), grid(2, 2));
  EXPECT_NEAR(f.solid_fraction[0], 0.7 * 0.4, kTol);
  EXPECT_NEAR(f.solid_fraction[1], 0.3 * 0.4, kTol);
  EXPECT_NEAR(f.solid_fraction[2], 0.7 * 0.6, kTol);
  EXPECT_NEAR(f.solid_fraction[3], 0.3 * 0.6, kTol);
}

TEST(Fields, HexagonOnACellCornerGivesAQuarterToEachCell) {
  // A regular hexagon with a flat bottom is symmetric about both axes through its centroid.
  const double area = 0.5 * kCell * kCell;
  World w = world_of(6, area);
  add_host(w, 0, {kCell, kCell}, 0.0, 0);
  const Fields f = coarse_grain(w, all_hosts(w), grid(2, 2));
  for (double s : f.solid_fraction) EXPECT_NEAR(s, 0.25 * area / (kCell * kCell), kTol);
  // Rotated by an arbitrary angle, the four cells still hold its whole area.
  w.hosts.angle[0] = 0.3;
  const Fields g = coarse_grain(w, all_hosts(w), grid(2, 2));
  double sum = 0.0;
  for (double s : g.solid_fraction) sum += s;
  EXPECT_NEAR(sum, area / (kCell * kCell), kTol);
}

TEST(Fields, CircleAreaIsTheParticleArea) {
  const double area = 0.2 * kCell * kCell;
  World w = world_of(0, area);
  add_host(w, 0, {0.5 * kCell, 0.5 * kCell}, 0.7, 0);
  const Fields f = coarse_grain(w, all_hosts(w), grid(1, 1));
  EXPECT_NEAR(f.solid_fraction[0], 0.2, kTol);
}

TEST(Fields, VelocityIsMassWeightedAndTemperatureIsTheSpread) {
  // Two equal squares in one cell moving at (1, 0) and (-1, 2) m/s: u = (0, 1), and
  // T = (|(1,-1)|^2 + |(-1,1)|^2) / (2 * 2) = 1 m^2/s^2. A third square alone in the next
  // cell has no spread.
  const double side = 0.4 * kCell;
  World w = world_of(4, side * side);
  add_host(w, 0, {0.25 * kCell, 0.5 * kCell}, 0.0, 0);
  add_host(w, 0, {0.75 * kCell, 0.5 * kCell}, 0.0, 0);
  add_host(w, 0, {1.5 * kCell, 0.5 * kCell}, 0.0, 0);
  w.hosts.vx = {1.0, -1.0, 3.0};
  w.hosts.vy = {0.0, 2.0, -1.0};
  const Fields f = coarse_grain(w, all_hosts(w), grid(2, 1));
  EXPECT_NEAR(f.vx[0], 0.0, 1e-12);
  EXPECT_NEAR(f.vy[0], 1.0, 1e-12);
  EXPECT_NEAR(f.temperature[0], 1.0, 1e-12);
  EXPECT_NEAR(f.vx[1], 3.0, 1e-12);
  EXPECT_NEAR(f.vy[1], -1.0, 1e-12);
  EXPECT_NEAR(f.temperature[1], 0.0, 1e-12);
  EXPECT_NEAR(f.mass[0], 2.0 * w.hosts.mass[0], 1e-15);
}

TEST(Fields, TimeAverageWeighsVelocityByMass) {
  World w = world_of(4, kCell * kCell);
  add_host(w, 0, {0.5 * kCell, 0.5 * kCell}, 0.0, 0);
  const Grid g = grid(1, 1);
  FieldAverage avg;
  w.hosts.vx = {2.0};
  avg.add(coarse_grain(w, all_hosts(w), g));
  w.hosts.x[0] = 5 * kCell;  // the cell is empty in the second frame
  avg.add(coarse_grain(w, all_hosts(w), g));
  const Fields m = avg.mean();
  EXPECT_EQ(avg.frames(), 2);
  EXPECT_NEAR(m.solid_fraction[0], 0.5, kTol);
  EXPECT_NEAR(m.vx[0], 2.0, 1e-12);  // the empty frame carries no mass, so no zero velocity
}

TEST(Fields, OrificeVoidageOfAFullAndAnEmptyBox) {
  // The orifice box |x| < D_o/2, 0 < y < D_o with D_o = 2 cells, tiled by four squares.
  World w = world_of(4, kCell * kCell);
  EXPECT_NEAR(orifice_voidage(w, 2 * kCell), 1.0, kTol);
  for (double x : {-0.5, 0.5})
    for (double y : {0.5, 1.5}) add_host(w, 0, {x * kCell, y * kCell}, 0.0, 0);
  EXPECT_NEAR(orifice_voidage(w, 2 * kCell), 0.0, kTol);
  w.hosts.y[3] += 10 * kCell;  // one square leaves the box
  EXPECT_NEAR(orifice_voidage(w, 2 * kCell), 0.25, kTol);
}

TEST(Fields, HopperGridIsSymmetricWithCellsOfTwoDiameters) {
  const double d = 2.877e-3;
  const Grid g = hopper_field_grid(0.2, 0.65, d);
  EXPECT_DOUBLE_EQ(g.cell, field_cell_diameters * d);
  EXPECT_DOUBLE_EQ(g.origin.x, -0.5 * g.nx * g.cell);
  EXPECT_GE(g.nx * g.cell, 0.2);
  EXPECT_LT(g.origin.y, -5.0 * d);            // covers the jet down to the exit line
  EXPECT_GE(g.origin.y + g.ny * g.cell, 0.65);  // and the bin to its top
}

TEST(Coordination, CountsHostsWhoseSubspheresOverlap) {
  // Squares of side a in a row: 0 and 1 overlap by half a sub-sphere diameter, 2 is a
  // full d_s clear of 1, 3 touches 2. Walls do not count.
  const double d_s = 5e-4, a = 0.01;
  World w = world_of(4, a * a, d_s);
  add_host(w, 0, {0.0, 0.0}, 0.0, 0);
  add_host(w, 0, {a + 0.5 * d_s, 0.0}, 0.0, 0);
  add_host(w, 0, {2 * a + 2.5 * d_s, 0.0}, 0.0, 0);
  add_host(w, 0, {3 * a + 2.9 * d_s, 0.0}, 0.0, 0);
  w.walls.push_back({{-1.0, -0.5 * a}, {1.0, -0.5 * a}});
  const std::vector<int32_t> z = coordination_numbers(w);
  EXPECT_EQ(z, (std::vector<int32_t>{1, 1, 1, 1}));
  add_host(w, 0, {-0.3 * a, a + 0.5 * d_s}, 0.0, 0);  // on top of 0, clear of 1
  EXPECT_EQ(coordination_numbers(w), (std::vector<int32_t>{2, 1, 1, 1, 1}));
}

}  // namespace
}  // namespace sipdem

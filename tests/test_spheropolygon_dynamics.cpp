// The spheropolygon representation through the whole stepper (spheropolygon_forces.hpp):
// drops face-down and corner-down on a wall and on a free copy, with no gravity, give the
// configured restitution whatever the number of contacts (damping per host pair), and
// conserve kinetic energy at e = 1; a square resting face-on on a fixed square, or on a
// wall, under gravity tilted to theta sticks below atan(mu) and slides above it with
// a = g (sin theta - mu cos theta) (block on an incline, docs/validation.md); and concave
// spheropolygons (below).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>


#include "sipdem/geometry/spheropolygon.hpp"
#include "sipdem/integrate/stepper.hpp"
#include "sipdem/physics/restitution.hpp"
#include "sipdem/physics/spheropolygon_forces.hpp"
#include "sipdem/world/world.hpp"

#include "paper_grain.hpp"
#include "point_in_polygon.hpp"
#include "single_thread.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;
using grain::kArea;
using grain::kDs;
using grain::kK;
constexpr double kRounding = 0.5 * kDs;
constexpr double kG = standard_gravity;
const double kDeq = std::sqrt(4.0 * kArea / pi);

HostShape sphero_shape(int sides) {
  return make_spheropolygon_host_shape({sides, kArea}, kRounding, grain::kDensity, grain::kThickness);
}

// The lowest point of host shape s at angle phi, below its centroid (> 0).
double depth_below(const HostShape& s, double phi) {
  double lowest = 0.0;
  for (Vec2 v : s.spheropolygon.core) lowest = std::min(lowest, rotate(v, phi).y);
  return -lowest + s.spheropolygon.rounding;
}

void configure(Stepper& s, double zeta, double mu, double dt) {
  s.representation = Representation::spheropolygon;
  s.model = Model::rigid;
  s.dt = dt;
  s.contact = {kK, kK, zeta, zeta, mu};
  s.neighbor.skin = kRounding;
  s.neighbor.lo = {-0.02, -0.02};
  s.neighbor.hi = {0.02, 0.02};
}

double kinetic_energy(const World& w) {
  double ke = 0.0;
  for (size_t i = 0; i < w.hosts.size(); ++i)
    if (w.hosts.inv_mass[i] > 0.0)
      ke += 0.5 * w.hosts.mass[i] * (w.hosts.vx[i] * w.hosts.vx[i] + w.hosts.vy[i] * w.hosts.vy[i]) +
            0.5 / w.hosts.inv_inertia[i] * w.hosts.omega[i] * w.hosts.omega[i];
  return ke;
}

enum class Target { wall, free_copy };
enum class Landing { face, corner };

struct Drop {
  double e = 0.0;              // measured restitution
  double ke_ratio = 0.0;       // kinetic energy after / before
  int64_t most_contacts = 0;   // manifold points at once
};

// A host falls at 0.1 m/s (no gravity) face-down (angle 0 puts a side at the bottom) or
// corner-down (turned by pi / n) onto a wall at y = 0 or onto a free copy of itself lying
// face-up, from a gap of 2e-5 m, and is followed until three contact times after touching.
Drop drop(int sides, double e, Landing landing, Target target) {
  const SingleThread one;
  const double v = 0.1, gap = 2e-5;
  World w;
  w.gravity = {0.0, 0.0};
  w.shapes.push_back(sphero_shape(sides));
  const HostShape& s = w.shapes[0];
  const double phi = landing == Landing::face ? 0.0 : pi / sides;
  const double zeta = damping_ratio_for_restitution(e);
  const double m_eff = target == Target::wall ? s.mass : 0.5 * s.mass;
  const double tc = contact_time(kK, m_eff, zeta);
  if (target == Target::wall)
    w.walls.push_back(Wall{{-0.01, 0.0}, {0.01, 0.0}, 0.5, true});
  else  // the copy turned by pi lies face-up, its top face at y = 0 (its bottom at angle 0)
    add_host(w, 0, {0.0, -depth_below(s, 0.0)}, pi, 0);
  add_host(w, 0, {0.0, depth_below(s, phi) + gap}, phi, 0);
  const size_t top = w.hosts.size() - 1;
  w.hosts.vy[top] = target == Target::wall ? -v : -0.5 * v;
  if (target == Target::free_copy) w.hosts.vy[0] = 0.5 * v;
  Stepper st;
  configure(st, zeta, 0.5, tc / 500.0);
  prepare(w, st);
  Drop d;
  const double ke0 = kinetic_energy(w);
  const int steps = static_cast<int>((gap / v + 3.0 * tc) / st.dt);
  for (int k = 0; k < steps; ++k) {
    step(w, st);
    d.most_contacts = std::max(d.most_contacts, st.contacts.contacts + st.contacts.wall_contacts);
  }
  const double v_rel = w.hosts.vy[top] - (target == Target::wall ? 0.0 : w.hosts.vy[0]);
  d.e = v_rel / v;
  d.ke_ratio = kinetic_energy(w) / ke0;
  return d;
}

TEST(SpheropolygonDynamics, FaceAndCornerDropsGiveTheConfiguredRestitution) {
  for (int sides : {3, 4, 6})
    for (Target target : {Target::wall, Target::free_copy})
      for (Landing landing : {Landing::face, Landing::corner})
        for (double e : {0.1, 0.5, 0.9}) {
          const Drop d = drop(sides, e, landing, target);
          const char* what = landing == Landing::face ? "face" : "corner";
          const char* on = target == Target::wall ? "wall" : "copy";
          std::printf("  %d-gon %s on %s, e = %.1f: measured %.4f (%.2f %%), %lld contacts\n", sides, what, on, e,
                      d.e, 100.0 * (d.e / e - 1.0), static_cast<long long>(d.most_contacts));
          // a face lands on two contacts, a corner on one
          EXPECT_EQ(d.most_contacts, landing == Landing::face ? 2 : 1) << sides << " " << what << " " << on;
          EXPECT_NEAR(d.e, e, 0.05 * e) << sides << "-gon " << what << " on " << on;
        }
}

TEST(SpheropolygonDynamics, ElasticDropsConserveKineticEnergy) {
  for (int sides : {3, 4, 6})
    for (Target target : {Target::wall, Target::free_copy})
      for (Landing landing : {Landing::face, Landing::corner}) {
        const Drop d = drop(sides, 1.0, landing, target);
        EXPECT_NEAR(d.ke_ratio, 1.0, 1e-3) << sides << (landing == Landing::face ? " face" : " corner")
                                           << (target == Target::wall ? " on wall" : " on copy");
      }
}

// A square resting face-on on a fixed square (inv_mass = inv_inertia = 0) or on a wall,
// mu = 0.5 on both; gravity turned by theta, g = standard_gravity (sin theta, -cos theta).
class SquareOnSupport {
 public:
  explicit SquareOnSupport(Target support) {
    w.shapes.push_back(sphero_shape(4));
    const HostShape& s = w.shapes[0];
    const double below = depth_below(s, 0.0);
    w.gravity = {0.0, -kG};
    // the slider starts uphill of the support's centre, so it can slide 1.6 mm on the face
    const double x0 = -0.8e-3;
    if (support == Target::wall) {
      w.walls.push_back(Wall{{-0.01, 0.0}, {0.01, 0.0}, kMu, true});
    } else {
      add_host(w, 0, {0.0, -below}, 0.0, 0);
      w.hosts.inv_mass[0] = 0.0;
      w.hosts.inv_inertia[0] = 0.0;
    }
    add_host(w, 0, {x0, below - s.mass * kG / (2.0 * kK)}, 0.0, 0);
    slider = w.hosts.size() - 1;
    const double zeta = damping_ratio_for_restitution(0.5);
    configure(s_, zeta, kMu, contact_time(kK, s.mass, zeta) / 100.0);
    for (Wall& wl : w.walls) wl.friction = kMu;
    prepare(w, s_);
  }

  template <class F>
  void run(double duration, double theta0, double theta1, F&& each_step) {
    const int steps = static_cast<int>(std::lround(duration / s_.dt));
    for (int k = 1; k <= steps; ++k) {
      const double th = theta0 + (theta1 - theta0) * k / steps;
      w.gravity = {kG * std::sin(th), -kG * std::cos(th)};
      step(w, s_);
      each_step();
    }
  }
  void run(double duration, double theta0, double theta1) { run(duration, theta0, theta1, [] {}); }

  static constexpr double kMu = 0.5;
  SingleThread one;
  World w;
  Stepper s_;
  size_t slider = 0;
};

double deg(double d) { return d * pi / 180.0; }

void expect_sticks(Target support) {
  SquareOnSupport sq(support);
  sq.run(0.02, 0.0, 0.0);
  const double theta = std::atan(SquareOnSupport::kMu) - deg(1.0);
  sq.run(0.05, 0.0, theta);
  const size_t i = sq.slider;
  const double x0 = sq.w.hosts.x[i], y0 = sq.w.hosts.y[i];
  double max_disp = 0.0, max_angle = 0.0;
  sq.run(0.3, theta, theta, [&] {
    const Hosts& h = sq.w.hosts;
    max_disp = std::max(max_disp, std::hypot(h.x[i] - x0, h.y[i] - y0));
    max_angle = std::max(max_angle, std::abs(h.angle[i]));
  });
  std::printf("  %s, theta = %.2f deg: displacement over 0.3 s at most %.3g m (%.3g d_eq), angle %.3g rad\n",
              support == Target::wall ? "wall" : "fixed square", theta * 180 / pi, max_disp, max_disp / kDeq,
              max_angle);
  // The springs' elastic deflection is M g sin theta / (2 k_t) ~ 1e-7 m; a lost spring
  // (a contact re-keyed) or a viscous law would creep by more than 1e-2 d_eq in 0.3 s.
  EXPECT_LT(max_disp, 1e-4 * kDeq);
  EXPECT_LT(max_angle, 1e-4);
}

void expect_slides(Target support) {
  SquareOnSupport sq(support);
  sq.run(0.02, 0.0, 0.0);
  const double mu = SquareOnSupport::kMu;
  const double theta = std::atan(mu) + deg(1.0);
  sq.run(0.02, 0.0, theta);
  sq.run(0.01, theta, theta);
  const size_t i = sq.slider;
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  const double t0 = sq.w.time;
  sq.run(0.08, theta, theta, [&] {
    const double t = sq.w.time - t0, v = sq.w.hosts.vx[i];
    st += t, sv += v, stt += t * t, stv += t * v;
    ++n;
  });
  const double a = (n * stv - st * sv) / (n * stt - st * st);
  const double want = kG * (std::sin(theta) - mu * std::cos(theta));
  std::printf("  %s, theta = %.2f deg: a = %.5g m/s^2 vs g (sin - mu cos) = %.5g (%.3f %%), at x = %.3g m\n",
              support == Target::wall ? "wall" : "fixed square", theta * 180 / pi, a, want, 100 * (a / want - 1),
              sq.w.hosts.x[i]);
  EXPECT_NEAR(a, want, 0.01 * want);
}

TEST(SpheropolygonFriction, SquareSticksOnFixedSquareBelowFrictionAngle) { expect_sticks(Target::free_copy); }
TEST(SpheropolygonFriction, SquareSlidesOnFixedSquareAboveFrictionAngle) { expect_slides(Target::free_copy); }
TEST(SpheropolygonFriction, SquareSticksOnWallBelowFrictionAngle) { expect_sticks(Target::wall); }
TEST(SpheropolygonFriction, SquareSlidesOnWallAboveFrictionAngle) { expect_slides(Target::wall); }


// --- concave spheropolygons ----------------------------------------------------------------
// A concave core is its outline's equal-area inward offset cut into convex pieces on one
// rigid host (spheropolygon.hpp, spheropolygon_forces.hpp). The dilated pieces make up a
// body of area A; a disc pressed anywhere along an L, its re-entrant corner included, meets
// only the outline's sides and convex corners, as deep as the true distance says; a cross and
// an L rest on a floor on their bottom side's two end contacts; and a cross pressed into
// another's re-entrant corner passes its weight through that corner.

// A plus sign of two l x w bars crossing at their centres, and an L of a 2 x 1 and a 1 x 3 bar.
std::vector<Vec2> cross_outline(double l, double w) {
  const double a = 0.5 * l, b = 0.5 * w;
  return {{b, -a}, {b, -b}, {a, -b}, {a, b}, {b, b}, {b, a}, {-b, a}, {-b, b}, {-a, b}, {-a, -b}, {-b, -b}, {-b, -a}};
}
const std::vector<Vec2> kL = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};

HostShape concave_shape(const std::vector<Vec2>& outline, double angle = 0.0) {
  std::vector<Vec2> v = outline;
  for (Vec2& p : v) p = rotate(p, angle);
  return make_spheropolygon_host_shape(make_outline_shape(v, kArea), kRounding, grain::kDensity, grain::kThickness);
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double t = std::clamp(dot(p - a, e) / dot(e, e), 0.0, 1.0);
  return norm(a + e * t - p);
}

// The distance from p to the polygon's boundary.
double distance_to_outline(Vec2 p, const std::vector<Vec2>& v) {
  double d = 1e300;
  for (size_t k = 0; k < v.size(); ++k) d = std::min(d, distance_to_segment(p, v[k], v[(k + 1) % v.size()]));
  return d;
}

TEST(ConcaveSpheropolygon, DilatedPiecesHaveTheAreaA) {
  const HostShape s = concave_shape(cross_outline(3.0, 1.0), 0.3);
  const Spheropolygon& sp = s.spheropolygon;
  ASSERT_EQ(sp.piece_count(), 5u) << "the centre square and the four arms";
  EXPECT_LT(std::abs(dilated_area(sp.core, sp.rounding) / kArea - 1.0), 1e-12);
  // The union of the dilated pieces on a grid of cell centres: a point within r of a piece.
  double lo = 0.0;
  for (Vec2 v : sp.core) lo = std::min({lo, v.x, v.y});
  lo -= 1.01 * sp.rounding;
  const int cells = 1500;
  const double hcell = -2.0 * lo / cells;
  long in = 0;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      const Vec2 p{lo + (i + 0.5) * hcell, lo + (j + 0.5) * hcell};
      for (size_t q = 0; q < sp.piece_count() && true; ++q) {
        const int32_t b = sp.piece_begin[q], e = sp.piece_begin[q + 1];
        bool inside = true;
        double d = 1e300;
        for (int32_t k = b; k < e; ++k) {
          const Vec2 u = sp.piece_vertex[static_cast<size_t>(k)], w = sp.piece_vertex[static_cast<size_t>(k + 1 < e ? k + 1 : b)];
          inside = inside && cross(w - u, p - u) >= 0.0;
          d = std::min(d, distance_to_segment(p, u, w));
        }
        if (inside || d <= sp.rounding) {
          ++in;
          break;
        }
      }
    }
  const double grid = static_cast<double>(in) * hcell * hcell;
  std::printf("  cross, equal_area: dilated pieces on a %d^2 grid %.6e m^2, A = %.6e m^2\n", cells, grid, kArea);
  EXPECT_LT(std::abs(grid / kArea - 1.0), 3e-4);
}

// A world of one concave host at the origin and a disc host (its radius r_d) at p.
struct Probe {
  World w;
  WorldCores cores;
  HostRotations rot;
};
void place(Probe& pr, Vec2 p) {
  pr.w.hosts.x[1] = p.x, pr.w.hosts.y[1] = p.y;
  compute_host_rotations(pr.w.hosts, pr.rot);
  place_cores(pr.w, pr.rot, pr.cores);
}

// The disc is pressed along the L's whole outline, the re-entrant corner included, at a
// fixed overlap: every kept contact's normal is an outline side's (the disc within reach of
// that side) or, at a convex corner, the corner-to-centre direction, and the deepest equals
// the overlap of the true distance; the unfiltered piece manifolds do give ghosts there.
TEST(ConcaveSpheropolygon, DiscInTheReentrantCornerMeetsOnlyTheOutline) {
  Probe pr;
  pr.w.shapes.push_back(concave_shape(kL));
  pr.w.shapes.push_back(make_spheropolygon_host_shape({0, 0.3 * kArea}, kRounding, grain::kDensity, grain::kThickness));
  ASSERT_EQ(pr.w.shapes[0].spheropolygon.piece_count(), 2u);
  add_host(pr.w, 0, {0.0, 0.0}, 0.0, 0);
  add_host(pr.w, 1, {1.0, 1.0}, 0.0, 0);
  const std::vector<Vec2>& core = pr.w.shapes[0].spheropolygon.core;
  const double r = kRounding, rd = pr.w.shapes[1].spheropolygon.rounding, reach = r + rd;
  const size_t n = core.size();
  int checked = 0, ghosts_unfiltered = 0, corner_pairs = 0;
  for (double overlap_frac : {0.01, 0.1, 0.4})
    for (size_t k = 0; k < n; ++k)
      for (int s = 0; s <= 40; ++s) {
        // a point of side k, pushed out along the side's normal (and round the corners)
        const Vec2 a = core[k], b = core[(k + 1) % n];
        const Vec2 e = b - a, nrm = Vec2{e.y, -e.x} * (1.0 / norm(e));
        const double t = -0.2 + 1.4 * s / 40.0;
        Vec2 p = a + e * t + nrm * (reach * (1.0 - overlap_frac));
        const double dist = distance_to_outline(p, core);
        if (inside_polygon(p, core) || !(dist < reach)) continue;  // into the other bar, or round a corner out of reach
        place(pr, p);
        std::vector<PieceManifold> found;
        const int points = host_manifolds(pr.cores, 0, 1, found);
        ASSERT_GT(points, 0) << "the disc overlaps the L and got no contact";
        // a side's normal with the disc within reach of it, or a convex corner's direction to the centre
        const auto real_normal = [&](Vec2 out) {
          for (size_t j = 0; j < n; ++j) {
            const Vec2 u = core[j], v = core[(j + 1) % n], ej = v - u, to = p - u;
            if (norm(out - Vec2{ej.y, -ej.x} * (1.0 / norm(ej))) < 1e-9 && distance_to_segment(p, u, v) < reach)
              return true;
            if (cross(u - core[(j + n - 1) % n], ej) > 0.0 && norm(out - to * (1.0 / norm(to))) < 1e-9) return true;
          }
          return false;
        };
        double deepest = 0.0;
        for (const PieceManifold& f : found)
          for (int q = 0; q < f.m.count; ++q) {
            const Vec2 out = f.m.normal * -1.0;  // the L is A: its outward normal
            EXPECT_TRUE(real_normal(out)) << "a ghost normal (" << out.x << ", " << out.y << ") at (" << p.x << ", "
                                          << p.y << ")";
            deepest = std::max(deepest, f.m.points[q].overlap);
          }
        EXPECT_NEAR(deepest, reach - dist, 1e-12 * reach) << "at (" << p.x << ", " << p.y << ")";
        corner_pairs += found.size() > 1;
        ++checked;
        // the same pieces without the outline rule
        for (size_t pa = 0; pa < 2; ++pa) {
          const Manifold m = collide_spheropolygons(placed_piece(pr.cores, pa), placed_piece(pr.cores, 2));
          for (int q = 0; q < m.count; ++q) ghosts_unfiltered += !real_normal(m.normal * -1.0);
        }
      }
  std::printf("  %d disc positions along the L, %d touching both pieces; unfiltered ghosts %d\n", checked, corner_pairs,
              ghosts_unfiltered);
  EXPECT_GT(checked, 500);
  EXPECT_GT(corner_pairs, 10) << "the re-entrant corner was not probed";
  EXPECT_GT(ghosts_unfiltered, 0) << "the pieces alone give no ghost here: the test would not see the rule";
}

// A host set down on a floor at rest under gravity, on the side at its bottom, settles on that
// side's two end contacts (x1 < x2 about the centroid) loaded by the lever rule, F1 = M g x2 /
// (x2 - x1), F2 = -M g x1 / (x2 - x1); its centroid sinks by the overlap there,
// (F1 x2 - F2 x1) / (k_n (x2 - x1)). Then it stays at rest. An L's bottom side ends at a
// corner its two pieces share: a contact there counted twice would give three points.
void rests_on_a_floor(const std::vector<Vec2>& outline, const char* name) {
  const SingleThread one;
  World w;
  w.shapes.push_back(concave_shape(outline));
  const HostShape& s = w.shapes[0];
  double x1 = 1e300, x2 = -1e300;
  const double bottom = depth_below(s, 0.0);
  for (Vec2 v : s.spheropolygon.core)
    if (v.y - s.spheropolygon.rounding < -bottom + 1e-12 * bottom) x1 = std::min(x1, v.x), x2 = std::max(x2, v.x);
  w.walls.push_back(Wall{{-0.01, 0.0}, {0.01, 0.0}, 0.5, true});
  add_host(w, 0, {0.0, bottom}, 0.0, 0);
  const double m = s.mass, tc = contact_time(kK, m, damping_ratio_for_restitution(0.3));
  Stepper st;
  configure(st, damping_ratio_for_restitution(0.3), 0.5, tc / 100.0);
  prepare(w, st);
  const int settle = static_cast<int>(40.0 * tc / st.dt);
  for (int k = 0; k < settle; ++k) step(w, st);
  const double x0 = w.hosts.x[0], y0 = w.hosts.y[0], phi0 = w.hosts.angle[0];
  double most_v = 0.0, most_omega = 0.0;
  for (int k = 0; k < settle; ++k) {
    step(w, st);
    most_v = std::max(most_v, std::hypot(w.hosts.vx[0], w.hosts.vy[0]));
    most_omega = std::max(most_omega, std::abs(w.hosts.omega[0]));
    EXPECT_EQ(st.contacts.wall_contacts, 2) << name << ", step " << k;
  }
  const double weight = m * standard_gravity, f1 = weight * x2 / (x2 - x1), f2 = -weight * x1 / (x2 - x1);
  const double sink = bottom - w.hosts.y[0], expected = (f1 * x2 - f2 * x1) / (kK * (x2 - x1));
  std::printf("  %s on a floor: sink %.6e m (lever rule %.6e), |v| <= %.2e m/s, |omega| <= %.2e rad/s\n", name,
              sink, expected, most_v, most_omega);
  EXPECT_NEAR(sink, expected, 1e-3 * expected) << name;
  EXPECT_LT(most_v, 1e-6) << name;
  EXPECT_LT(most_omega, 1e-4) << name;
  EXPECT_LT(std::abs(w.hosts.x[0] - x0), 1e-9) << name;
  EXPECT_LT(std::abs(w.hosts.y[0] - y0), 1e-9) << name;
  EXPECT_LT(std::abs(w.hosts.angle[0] - phi0), 1e-7) << name;
}

TEST(ConcaveSpheropolygon, CrossAndLRestOnAFloor) {
  rests_on_a_floor(cross_outline(3.0, 1.0), "cross");
  rests_on_a_floor(kL, "L");
}

// Cross A is held fixed; cross B's lower arm lies in A's upper-right re-entrant corner, its
// left side along A's upper arm's right side, its end above A's right arm. Gravity turned
// into the corner, (-g, -g) / sqrt(2), presses B's arm into it: B comes to rest held by the
// interlock, and A carries B's weight M g through the corner's two sides, the force on A
// along the push.
TEST(ConcaveSpheropolygon, InterlockedCrossesCarryASidewaysLoad) {
  const SingleThread one;
  World w;
  const double g = standard_gravity / std::sqrt(2.0);
  w.gravity = {-g, -g};
  w.shapes.push_back(concave_shape(cross_outline(3.0, 1.0)));
  const HostShape& s = w.shapes[0];
  double half_width = 0.0, arm = 0.0;  // of the core: its arms' half width and reach
  for (Vec2 v : s.spheropolygon.core) half_width = std::max(half_width, std::min(std::abs(v.x), std::abs(v.y))), arm = std::max(arm, v.x);
  const double r = s.spheropolygon.rounding, gap = 1e-6;
  add_host(w, 0, {0.0, 0.0}, 0.0, 0);
  add_host(w, 0, {2.0 * half_width + 2.0 * r + gap, arm + half_width + 2.0 * r + gap}, 0.0, 0);
  w.hosts.inv_mass[0] = 0.0, w.hosts.inv_inertia[0] = 0.0;  // A does not move
  const double m = s.mass, tc = contact_time(kK, m, damping_ratio_for_restitution(0.3));
  Stepper st;
  configure(st, damping_ratio_for_restitution(0.3), 0.5, tc / 100.0);
  prepare(w, st);
  const Vec2 start{w.hosts.x[1], w.hosts.y[1]};
  const int steps = static_cast<int>(400.0 * tc / st.dt);
  for (int k = 0; k < steps; ++k) step(w, st);
  const Vec2 on_a{w.hosts.fx[0] - w.hosts.mass[0] * w.gravity.x, w.hosts.fy[0] - w.hosts.mass[0] * w.gravity.y};
  const double weight = m * standard_gravity;
  const double moved = std::hypot(w.hosts.x[1] - start.x, w.hosts.y[1] - start.y);
  std::printf("  interlock: force on A (%.6e, %.6e) N, M g = %.6e N; B moved %.3e m, |v| %.2e m/s, %lld points\n",
              on_a.x, on_a.y, weight, moved, std::hypot(w.hosts.vx[1], w.hosts.vy[1]),
              static_cast<long long>(st.contacts.contacts));
  EXPECT_NEAR(on_a.x, -m * g, 1e-3 * weight);
  EXPECT_NEAR(on_a.y, -m * g, 1e-3 * weight);
  EXPECT_LT(moved, 0.01 * half_width) << "B slipped out of the corner";
  EXPECT_LT(std::hypot(w.hosts.vx[1], w.hosts.vy[1]), 1e-5);
  // every contact normal is a side's (the crosses' sides are all along x or y; a ghost's, off a
  // centre square's side or corner, would be far off), and both
  // sides of the corner carry load
  std::vector<PieceManifold> found;
  host_manifolds(st.cores, 0, 1, found);
  bool along_x = false, along_y = false;
  for (const PieceManifold& f : found) {
    EXPECT_LT(std::min(std::abs(f.m.normal.x), std::abs(f.m.normal.y)), 1e-3)  // B settles turned by ~1e-4
        << "a normal (" << f.m.normal.x << ", " << f.m.normal.y << ") not along a side";
    along_x = along_x || std::abs(f.m.normal.x) > 0.999;
    along_y = along_y || std::abs(f.m.normal.y) > 0.999;
  }
  EXPECT_TRUE(along_x && along_y) << "the load did not pass through both sides of the corner";
  EXPECT_LT(kinetic_energy(w), 1e-12);
}

}  // namespace
}  // namespace sipdem

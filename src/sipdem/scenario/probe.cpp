#include "sipdem/scenario/probe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double g_abs = standard_gravity;  // the onset tests' gravity

// One probe scene: the case's shape as shape 0, the case's stepper, no gravity, a
// neighbour box wide enough for everything a probe does near the origin.
struct Scene {
  World w;
  Stepper s;
  double span;  // half-width of the scene, m
};

Scene make_scene(const ResolvedCase& c) {
  Scene sc;
  sc.w.shapes.push_back({c.shape, c.decoration, c.mass, c.inertia, c.spheropolygon});
  sc.w.gravity = {0.0, 0.0};
  sc.s = case_stepper(c);
  sc.span = 20.0 * c.decoration.max_reach;
  sc.s.neighbor.lo = {-sc.span, -sc.span};
  sc.s.neighbor.hi = {sc.span, sc.span};
  return sc;
}

void add_floor(Scene& sc, double friction) { sc.w.walls.push_back(Wall{{-sc.span, 0.0}, {sc.span, 0.0}, friction, true}); }

// A host that does not move: zero inverse mass and inertia make every kick zero, while
// its mass stays for the dashpots' effective mass. The gather reads the rotational drag
// only with a drag on, and the siphpm update takes the host's accelerations as F/M and
// T/I through the same inverses, so both see a host at rest; its sub-spheres (siphpm)
// still deviate from their anchors under contact forces.
void fix_host(Hosts& h, size_t i) {
  h.inv_mass[i] = 0.0;
  h.inv_inertia[i] = 0.0;
}

// Lowest and highest point of the host's outline at a given angle, relative to the
// centroid: its cover's discs, or its spheropolygon core dilated by the rounding.
std::pair<double, double> vertical_extent(const HostShape& hs, double angle) {
  double lo = INFINITY, hi = -INFINITY;
  const auto extend = [&](Vec2 offset, double radius) {
    const double y = rotate(offset, angle).y;
    lo = std::min(lo, y - radius);
    hi = std::max(hi, y + radius);
  };
  if (!hs.spheropolygon.core.empty()) {
    for (const Vec2& v : hs.spheropolygon.core) extend(v, hs.spheropolygon.rounding);
  } else {
    for (const SubSphere& s : hs.decoration.subspheres) extend(s.offset, s.radius);
  }
  return {lo, hi};
}

// Spacing of the sub-spheres along the bottom face at angle 0 (0 for a one-disc circle).
double face_spacing(const Decoration& d) {
  double y_min = INFINITY;
  for (const SubSphere& s : d.subspheres) y_min = std::min(y_min, s.offset.y);
  std::vector<double> xs;
  for (const SubSphere& s : d.subspheres)
    if (s.offset.y - y_min < 1e-9 * d.max_reach) xs.push_back(s.offset.x);
  if (xs.size() < 2) return 0.0;
  std::sort(xs.begin(), xs.end());
  return xs[1] - xs[0];
}

// Height at which the host at angle 0, shifted by dx, just touches a copy at the origin
// turned by pi: for a cover the largest height any sub-sphere pair needs; flat faces of
// spheropolygons meet at their extents.
double resting_height_on_copy(const HostShape& hs, double dx) {
  if (!hs.spheropolygon.core.empty()) return vertical_extent(hs, pi).second - vertical_extent(hs, 0.0).first;
  const Decoration& d = hs.decoration;
  double y = -INFINITY;
  for (const SubSphere& u : d.subspheres)
    for (const SubSphere& l : d.subspheres) {
      const double rsum = u.radius + l.radius;
      const double gap_x = (dx + u.offset.x) - (-l.offset.x);
      if (std::abs(gap_x) >= rsum) continue;
      y = std::max(y, -l.offset.y - u.offset.y + std::sqrt(rsum * rsum - gap_x * gap_x));
    }
  return y;
}

int touching_pairs(const Stepper& s) { return static_cast<int>(s.contacts.contacts + s.contacts.wall_contacts); }

}  // namespace

std::string to_string(OnsetMode m) {
  switch (m) {
    case OnsetMode::slide: return "slide";
    case OnsetMode::tip: return "tip";
    case OnsetMode::roll: return "roll";
    case OnsetMode::none: return "none";
  }
  return "?";
}

namespace {

// One drop, its gap lengthened by `phase` of a step's travel.
DropResult drop_once(const ResolvedCase& c, double angle, ProbeTarget target, double phase) {
  Scene sc = make_scene(c);
  World& w = sc.w;
  double surface = 0.0;  // height of the target's top, m
  if (target == ProbeTarget::wall) {
    add_floor(sc, c.def.contact.wall_friction);
  } else {
    add_host(w, 0, {0.0, 0.0}, pi, 0);
    surface = vertical_extent(w.shapes[0], pi).second;
  }
  const double gap = probe_gap_fraction * c.def.subspheres.diameter + phase * probe_approach_speed * sc.s.dt;
  add_host(w, 0, {0.0, surface - vertical_extent(w.shapes[0], angle).first + gap}, angle, 0);
  const size_t i = w.hosts.size() - 1;
  w.hosts.vy[i] = -probe_approach_speed;
  prepare(w, sc.s);

  const auto normal_velocity = [&] { return w.hosts.vy[i] - (target == ProbeTarget::copy ? w.hosts.vy[0] : 0.0); };
  const double v_before = normal_velocity();
  DropResult r;
  // After the last touch, as many quiet steps as the contact lasted: under siphpm the
  // skin rings down meanwhile (it moves the host only with the restoring reaction on).
  const int64_t max_steps = static_cast<int64_t>(std::ceil(0.5 / sc.s.dt));
  int64_t first = -1, last = -1;
  for (int64_t k = 1; k <= max_steps; ++k) {
    step(w, sc.s);
    const int n = touching_pairs(sc.s);
    r.max_pairs = std::max(r.max_pairs, n);
    if (n > 0) {
      if (first < 0) first = k;
      last = k;
    } else if (first >= 0 && k - last > std::max<int64_t>(10, last - first)) {
      r.restitution = r.restitution_min = r.restitution_max = -normal_velocity() / v_before;
      r.spin_after = w.hosts.omega[i];
      r.contact_time = static_cast<double>(last - first + 1) * sc.s.dt;
      return r;
    }
  }
  throw std::runtime_error(fmt::format("probe: the dropped particle did not separate within {} steps", max_steps));
}

}  // namespace

DropResult drop_test(const ResolvedCase& c, double angle, ProbeTarget target) {
  DropResult mean;
  mean.restitution_min = INFINITY;
  mean.restitution_max = -INFINITY;
  for (int k = 0; k < probe_drop_phases; ++k) {
    const DropResult r = drop_once(c, angle, target, static_cast<double>(k) / probe_drop_phases);
    mean.restitution += r.restitution / probe_drop_phases;
    mean.spin_after += r.spin_after / probe_drop_phases;
    mean.contact_time += r.contact_time / probe_drop_phases;
    mean.restitution_min = std::min(mean.restitution_min, r.restitution);
    mean.restitution_max = std::max(mean.restitution_max, r.restitution);
    mean.max_pairs = std::max(mean.max_pairs, r.max_pairs);
  }
  return mean;
}

OnsetResult tilt_onset(const ResolvedCase& c, ProbeTarget target, double rate_deg_s) {
  Scene sc = make_scene(c);
  World& w = sc.w;
  w.gravity = {0.0, -g_abs};
  Vec2 start;
  if (target == ProbeTarget::wall) {
    add_floor(sc, c.def.contact.wall_friction);
    start = {0.0, -vertical_extent(w.shapes[0], 0.0).first};
  } else {
    add_host(w, 0, {0.0, 0.0}, pi, 0);
    fix_host(w.hosts, 0);
    // Sub-spheres face to face sit tip on tip, an equilibrium a tilt tips into the
    // groove downhill: start there, half a spacing on (no groove on a spheropolygon).
    const double dx = w.shapes[0].spheropolygon.core.empty() ? 0.5 * face_spacing(c.decoration) : 0.0;
    start = {dx, resting_height_on_copy(w.shapes[0], dx)};
  }
  add_host(w, 0, start, 0.0, 0);
  const size_t i = w.hosts.size() - 1;
  prepare(w, sc.s);
  const double dt = sc.s.dt;
  for (int64_t k = static_cast<int64_t>(std::ceil(probe_settle_time / dt)); k > 0; --k) step(w, sc.s);

  const double x0 = w.hosts.x[i], phi0 = w.hosts.angle[i];
  const double slide = probe_slide_fraction * c.def.subspheres.diameter;
  const bool circle = c.shape.sides == 0;
  OnsetResult r{90.0, OnsetMode::none, rate_deg_s};
  for (int64_t k = 1;; ++k) {
    const double theta_deg = rate_deg_s * static_cast<double>(k) * dt;
    if (theta_deg > 90.0) return r;
    const double theta = theta_deg * pi / 180.0;
    w.gravity = {g_abs * std::sin(theta), -g_abs * std::cos(theta)};
    step(w, sc.s);
    if (std::abs(w.hosts.angle[i] - phi0) > probe_tip_rotation)
      return {theta_deg, circle ? OnsetMode::roll : OnsetMode::tip, rate_deg_s};
    if (std::abs(w.hosts.x[i] - x0) > slide) return {theta_deg, OnsetMode::slide, rate_deg_s};
  }
}

ProbeReport run_probe(const ResolvedCase& c) {
  ProbeReport r;
  const bool circle = c.shape.sides == 0;
  // The turn that puts vertex 0 straight down (pi/N for a regular polygon).
  const Vec2 v0 = c.shape.outline.empty() ? Vec2{} : c.shape.outline.front();
  const double corner = circle ? 0.0 : c.shape.outline.empty() ? pi / c.shape.sides : -0.5 * pi - std::atan2(v0.y, v0.x);
  r.face_on_wall = drop_test(c, 0.0, ProbeTarget::wall);
  r.corner_on_wall = circle ? r.face_on_wall : drop_test(c, corner, ProbeTarget::wall);
  r.face_on_copy = drop_test(c, 0.0, ProbeTarget::copy);
  r.corner_on_copy = circle ? r.face_on_copy : drop_test(c, corner, ProbeTarget::copy);
  r.on_copy = tilt_onset(c, ProbeTarget::copy);
  r.on_wall = tilt_onset(c, ProbeTarget::wall);
  r.envelope = c.cover;
  return r;
}

}  // namespace sipdem

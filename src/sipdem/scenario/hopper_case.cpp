#include "sipdem/scenario/hopper_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "sipdem/physics/restitution.hpp"
#include "sipdem/scenario/hopper_geometry.hpp"
#include "sipdem/scenario/pour.hpp"

namespace sipdem {

std::string to_string(Model m) { return m == Model::siphpm ? "siphpm" : "rigid"; }
std::string to_string(Representation r) {
  return r == Representation::spheropolygon ? "spheropolygon" : "subspheres";
}

double case_rounding(const HopperCase& c) { return c.particles.rounding.value_or(0.5 * c.subspheres.diameter); }

Model case_model(const HopperCase& c) {
  return c.particles.representation == Representation::spheropolygon ? Model::rigid : c.subspheres.model;
}

std::string to_string(RestoringIntegrator i) { return i == RestoringIntegrator::exact ? "exact" : "explicit"; }

std::string to_string(ObstacleShape s) {
  return s == ObstacleShape::disc ? "disc" : s == ObstacleShape::segment ? "segment" : "none";
}

ShapeDef case_shape(const ParticlesDef& p) {
  switch (p.shape) {
    case ShapeKind::circle: return {0, p.area};
    case ShapeKind::rectangle: return make_rectangle_shape(p.aspect_ratio, p.area);
    case ShapeKind::vertices: return make_outline_shape(p.vertices, p.area);
    default: return {p.sides, p.area};
  }
}

std::string to_string(ShapeKind k) {
  switch (k) {
    case ShapeKind::circle: return "circle";
    case ShapeKind::rectangle: return "rectangle";
    case ShapeKind::vertices: return "vertices";
    default: return "polygon";
  }
}

std::string shape_name(const ParticlesDef& p) {
  switch (p.shape) {
    case ShapeKind::circle: return "circle";
    case ShapeKind::rectangle: return fmt::format("{:g}:1 rectangle", p.aspect_ratio);
    case ShapeKind::vertices: return fmt::format("{}-vertex outline", p.vertices.size());
    default: return fmt::format("{}-gon", p.sides);
  }
}

std::string to_string(Unclog u) {
  return u == Unclog::blow ? "blow" : u == Unclog::vibrate ? "vibrate" : "none";
}

std::string to_string(Colouring c) {
  return c == Colouring::speed ? "speed" : c == Colouring::species ? "species" : "layer";
}

Colouring colouring_named(const std::string& name) {
  return name == "speed" ? Colouring::speed : name == "species" ? Colouring::species : Colouring::layer;
}

double clog_detect_time(const HopperCase& c) { return c.clogging.detect_time.value_or(c.hopper.clog_time); }

std::string to_string(SizeDistribution d) {
  return d == SizeDistribution::uniform ? "uniform" : d == SizeDistribution::lognormal ? "lognormal" : "none";
}

std::vector<SpeciesDef> case_species(const HopperCase& c) {
  if (c.species.empty()) {
    SpeciesDef s;
    s.name = "particles";
    s.particles = c.particles;
    s.friction = c.contact.friction;
    s.count = c.particles.count;
    return {s};
  }
  std::vector<SpeciesDef> out = c.species;
  for (SpeciesDef& s : out) {  // the keys every species shares
    s.particles.thickness = c.particles.thickness;
    s.particles.representation = c.particles.representation;
    s.particles.rounding = c.particles.rounding;
  }
  if (out.front().fraction) {
    const int n = c.particles.count;
    int sum = 0;
    std::vector<std::pair<double, size_t>> remainder;
    for (size_t k = 0; k < out.size(); ++k) {
      const double share = *out[k].fraction * n;
      out[k].count = static_cast<int>(std::floor(share));
      sum += out[k].count;
      remainder.push_back({share - out[k].count, k});
    }
    std::stable_sort(remainder.begin(), remainder.end(), [](auto& a, auto& b) { return a.first > b.first; });
    for (size_t q = 0; sum < n; ++q, ++sum) ++out[remainder[q % remainder.size()].second].count;
  }
  for (SpeciesDef& s : out) s.particles.count = s.count;
  return out;
}

bool is_mixture(const HopperCase& c) { return c.species.size() > 1; }

double mixed_friction(double mu_a, double mu_b) { return std::sqrt(mu_a * mu_b); }

std::vector<double> species_diameters(const SpeciesDef& s, uint64_t seed, int index) {
  const double d = std::sqrt(4.0 * s.particles.area / std::numbers::pi);
  std::vector<double> out(static_cast<size_t>(s.count), d);
  if (s.size_distribution == SizeDistribution::none) return out;
  SplitMix64 rng{SplitMix64{seed ^ size_stream}.next() + static_cast<uint64_t>(index)};
  // lognormal: ln d normal with sigma^2 = ln(1 + spread^2), mean d_eq
  const double sigma2 = std::log1p(s.spread * s.spread);
  for (double& v : out) {
    if (s.size_distribution == SizeDistribution::uniform) {
      v = d * (1.0 + std::sqrt(3.0) * s.spread * (2.0 * rng.uniform() - 1.0));
    } else {  // Box-Muller
      const double u1 = rng.uniform(), u2 = rng.uniform();
      const double z = std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * std::numbers::pi * u2);
      v = d * std::exp(std::sqrt(sigma2) * z - 0.5 * sigma2);
    }
  }
  return out;
}

namespace {

HostShape particle_shape(const HopperCase& c, const ParticlesDef& p) {
  const ShapeDef shape = case_shape(p);
  return c.particles.representation == Representation::spheropolygon
             ? make_spheropolygon_host_shape(shape, case_rounding(c), p.density, c.particles.thickness)
             : make_host_shape(shape, c.subspheres.diameter, c.subspheres.placement, p.density, c.particles.thickness,
                               c.subspheres.circle, c.subspheres.spacing);
}

// The shape table and the charge: each species' shapes in turn, then the charge's species
// in a random order (a Fisher-Yates shuffle of the mixing stream), each particle taking
// the next shape of its species.
void resolve_charge(const HopperCase& c, ResolvedCase& r) {
  std::vector<int32_t> first(r.species.size()), label;
  for (size_t k = 0; k < r.species.size(); ++k) {
    const SpeciesDef& s = r.species[k];
    first[k] = static_cast<int32_t>(r.shapes.size());
    label.insert(label.end(), static_cast<size_t>(s.count), static_cast<int32_t>(k));
    const auto push = [&](const ParticlesDef& p) {
      r.shapes.push_back(particle_shape(c, p));
      r.shapes.back().species = static_cast<int32_t>(k);
    };
    if (s.size_distribution == SizeDistribution::none) {
      push(s.particles);
      continue;
    }
    for (double d : species_diameters(s, c.simulation.seed, static_cast<int>(k))) {
      ParticlesDef p = s.particles;
      p.area = 0.25 * std::numbers::pi * d * d;
      push(p);
    }
  }
  if (r.species.size() > 1) {
    SplitMix64 rng{c.simulation.seed ^ mix_stream};
    for (size_t i = label.size(); i-- > 1;) std::swap(label[i], label[rng.next() % (i + 1)]);
  }
  std::vector<int32_t> next = first;
  for (int32_t k : label) {
    const bool sized = r.species[static_cast<size_t>(k)].size_distribution != SizeDistribution::none;
    r.charge.push_back(sized ? next[static_cast<size_t>(k)]++ : first[static_cast<size_t>(k)]);
  }
  for (const HostShape& s : r.shapes) {
    r.largest_reach = std::max(r.largest_reach, s.decoration.max_reach);
    r.largest_equivalent_diameter =
        std::max(r.largest_equivalent_diameter, std::sqrt(4.0 * s.shape.area / std::numbers::pi));
    r.heaviest_mass = std::max(r.heaviest_mass, s.mass);
  }
}

// The "auto" stiffness of one shape: its bed column weight, or the impact of its grain.
struct AutoStiffness {
  double k_weight, k_impact, column_weight;
};
AutoStiffness auto_stiffness(const HopperCase& c, const ResolvedCase& r, const HostShape& s, double density) {
  const double d_eq = shape_properties(s.shape).equivalent_diameter;
  const double column_weight = assumed_solid_fraction * density * r.gravity * r.bed_height * d_eq * c.particles.thickness;
  const double impact_overlap = auto_stiffness_impact_overlap * c.subspheres.diameter;
  return {column_weight / (2.0 * auto_stiffness_overlap * c.subspheres.diameter),
          0.5 * s.mass * r.gravity * d_eq / (impact_overlap * impact_overlap), column_weight};
}

// The fields of ResolvedCase that describe one particle at its nominal area, from `first`.
void set_first_particle(const HopperCase& c, const ParticlesDef& first, ResolvedCase& r) {
  r.shape = case_shape(first);
  r.props = shape_properties(r.shape);
  const HostShape host = particle_shape(c, first);
  r.decoration = host.decoration;
  r.spheropolygon = host.spheropolygon;
  if (c.particles.representation == Representation::spheropolygon) {  // the dilated core has area A exactly, and no grooves
    r.cover = {};
    r.cover.envelope_area = r.cover.union_area = first.area;
    r.cover.envelope_equivalent_diameter = std::sqrt(4.0 * first.area / M_PI);
  } else {
    r.cover = cover_geometry(r.decoration);
  }
  r.mass = host.mass;
  r.inertia = host.inertia;
}

// simulation.skin, or "auto": half a sub-sphere diameter, the fastest whole discharge of the
// default case among a quarter, a half and a whole diameter; a spheropolygon's is
// kSpheropolygonSkinRoundings roundings, the fastest among one to four (docs/benchmarks.md,
// "A whole discharge"). A mixture takes its smallest.
constexpr int kSpheropolygonSkinRoundings = 3;
void set_case_skin(ResolvedCase& r) {
  if (r.def.simulation.skin) {
    r.skin = *r.def.simulation.skin;
    r.skin_reason = "set in the case file";
    return;
  }
  const bool spheropolygon = r.def.particles.representation == Representation::spheropolygon;
  r.skin = HUGE_VAL;
  for (const HostShape& h : r.shapes)
    r.skin = std::min(r.skin, spheropolygon ? kSpheropolygonSkinRoundings * h.spheropolygon.rounding
                                            : h.decoration.subspheres.front().radius);
  r.skin_reason = spheropolygon ? fmt::format("auto: {} spheropolygon roundings", kSpheropolygonSkinRoundings)
                                : "auto: half a sub-sphere diameter";
}

}  // namespace

ResolvedCase species_view(const ResolvedCase& c, size_t k) {
  ResolvedCase r = c;
  const SpeciesDef& s = c.species[k];
  set_first_particle(c.def, s.particles, r);
  const int count = r.def.particles.count;
  r.def.particles = s.particles;
  r.def.particles.count = count;
  r.def.contact.friction = s.friction;
  r.species = {s};
  r.shapes = {particle_shape(c.def, s.particles)};
  r.charge.assign(static_cast<size_t>(s.count), 0);
  if (!c.species_springs.empty()) r.species_springs = r.siphpm.springs = {c.species_springs[k]};
  set_case_skin(r);
  return r;
}

RestoringSpring restoring_spring(const SubspheresDef& sd, double k_c, const HostShape& s) {
  RestoringSpring r;
  r.m_p = sd.mass_fraction * s.mass / static_cast<double>(s.decoration.subspheres.size());
  r.k_r = sd.restoring_stiffness.value_or(auto_restoring_stiffness_factor * k_c);
  r.eta_r = sd.restoring_damping.value_or(2.0 * std::sqrt(r.k_r * r.m_p));
  return r;
}

ResolvedCase resolve(const HopperCase& c) {
  ResolvedCase r;
  r.def = c;
  r.species = case_species(c);
  resolve_charge(c, r);
  set_first_particle(c, r.species.front().particles, r);
  const bool spheropolygon = c.particles.representation == Representation::spheropolygon;

  const HopperGeometry g(c.hopper, c.obstacle);
  r.capacity = static_cast<int>(pour_sites(g, r.largest_reach, c.simulation.seed).size());
  double solid_area = 0.0;  // of the whole charge
  for (const SpeciesDef& s : r.species)
    if (s.size_distribution == SizeDistribution::none) solid_area += s.count * s.particles.area;
  for (const HostShape& s : r.shapes)
    if (r.species[static_cast<size_t>(s.species)].size_distribution != SizeDistribution::none) solid_area += s.shape.area;
  r.bed_height = g.height_for_area(solid_area / assumed_solid_fraction);

  if (c.contact.stiffness) {
    r.k_c = *c.contact.stiffness;
    r.k_c_reason = "set in the case file";
  } else {
    AutoStiffness k{0.0, 0.0, 0.0};  // the stiffest shape's
    for (const HostShape& s : r.shapes) {
      const AutoStiffness ks = auto_stiffness(c, r, s, r.species[static_cast<size_t>(s.species)].particles.density);
      if (std::max(ks.k_weight, ks.k_impact) > std::max(k.k_weight, k.k_impact)) k = ks;
    }
    const std::string of = r.shapes.size() > 1 ? fmt::format(", the stiffest of {} shapes", r.shapes.size()) : "";
    r.k_c = std::max(k.k_weight, k.k_impact);
    if (k.k_weight >= k.k_impact)
      r.k_c_reason = fmt::format(
          "auto: bed column weight {:.3g} N (phi {} x rho g h, h = {:.3f} m, over d_eq x t) on two contacts "
          "compresses each by {} % of d_s{}",
          k.column_weight, assumed_solid_fraction, r.bed_height, 100.0 * auto_stiffness_overlap, of);
    else
      r.k_c_reason = fmt::format(
          "auto: shallow bed (h = {:.3f} m); one sub-sphere pair stops a host arriving at sqrt(g d_eq) within {} % "
          "of d_s (the bed weight alone would ask {:.4g} N/m){}",
          r.bed_height, 100.0 * auto_stiffness_impact_overlap, k.k_weight, of);
  }
  r.zeta = damping_ratio_for_restitution(c.contact.restitution);
  r.zeta_wall = r.zeta;

  const SubspheresDef& sd = c.subspheres;
  const bool siphpm = case_model(c) == Model::siphpm;
  if (siphpm) {
    SiphpmParams& p = r.siphpm;
    p.k_c = r.k_c;
    p.reaction = sd.restoring_reaction;
    p.integrator = sd.restoring_integrator;
    for (const HostShape& s : r.shapes) p.springs.push_back(restoring_spring(sd, r.k_c, s));
    for (const SpeciesDef& s : r.species)
      r.species_springs.push_back(restoring_spring(sd, r.k_c, particle_shape(c, s.particles)));
    r.k_r_reason = sd.restoring_stiffness ? "set in the case file"
                                          : fmt::format("auto: {} k_c", auto_restoring_stiffness_factor);
    r.eta_r_reason = sd.restoring_damping ? "set in the case file"
                                          : "auto: critical damping of the sub-sphere oscillator, 2 sqrt(k_r m_p)";
  }
  // A spheropolygon face meets another with two contacts, damped per host pair, and a
  // corner at lever arm `reach`; a concave one's arm in another's notch meets its two sides
  // and its end, six contacts. A mixture takes the shape of the shortest step.
  for (size_t k = 0; k < r.shapes.size(); ++k) {
    const HostShape& s = r.shapes[k];
    TimeStepInputs ts{s.mass,
                      s.inertia,
                      s.decoration.max_reach,
                      spheropolygon ? (s.shape.sides == 0 ? 1 : s.spheropolygon.piece_count() > 1 ? 6 : 2) : std::max(1, s.decoration.per_side),
                      r.k_c,
                      r.zeta,
                      spheropolygon || c.contact.damping == Damping::per_host_pair};
    ts.spheropolygon = spheropolygon;
    if (siphpm) {  // each shape with its own sub-sphere mass and restoring spring
      ts.m_p = r.siphpm.springs[k].m_p;
      ts.k_r = r.siphpm.springs[k].k_r;
      ts.restoring_binds = r.siphpm.integrator == RestoringIntegrator::explicit_;
    }
    const TimeStepLimits limits = time_step_limits(ts);
    if (k == 0 || limits.dt < r.limits.dt) r.limits = limits;
  }
  if (c.simulation.dt) {
    r.dt = *c.simulation.dt;
    r.dt_reason = fmt::format("set in the case file ({:.3g} of the stability limit {:.3g} s)",
                              r.dt / r.limits.stability_limit, r.limits.stability_limit);
  } else {
    r.dt = r.limits.dt;
    r.dt_reason = "auto: " + r.limits.reason;
  }
  set_case_skin(r);
  return r;
}

Stepper case_stepper(const ResolvedCase& c) {
  Stepper s;
  s.model = case_model(c.def);
  s.representation = c.def.particles.representation;
  s.dt = c.dt;
  s.contact = {c.k_c, c.k_c, c.zeta, c.zeta_wall, c.species.front().friction, c.def.contact.damping};
  if (is_mixture(c.def)) {
    const size_t n = c.species.size();
    s.contact.species = static_cast<int32_t>(n);
    for (size_t a = 0; a < n; ++a)
      for (size_t b = 0; b < n; ++b) s.contact.pair_mu.push_back(mixed_friction(c.species[a].friction, c.species[b].friction));
  }
  s.siphpm = c.siphpm;
  s.neighbor.skin = c.skin;
  return s;
}

}  // namespace sipdem

#include "sipdem/scenario/hopper_case.hpp"

#include <algorithm>
#include <cmath>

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

double clog_detect_time(const HopperCase& c) { return c.clogging.detect_time.value_or(c.hopper.clog_time); }

ResolvedCase resolve(const HopperCase& c) {
  ResolvedCase r;
  r.def = c;
  r.shape = case_shape(c.particles);
  r.props = shape_properties(r.shape);
  const bool spheropolygon = c.particles.representation == Representation::spheropolygon;
  const HostShape host =
      spheropolygon ? make_spheropolygon_host_shape(r.shape, case_rounding(c), c.particles.density, c.particles.thickness)
                    : make_host_shape(r.shape, c.subspheres.diameter, c.subspheres.placement, c.particles.density,
                                      c.particles.thickness, c.subspheres.circle, c.subspheres.spacing);
  r.decoration = host.decoration;
  r.spheropolygon = host.spheropolygon;
  if (spheropolygon) {  // the dilated core has area A exactly, and no grooves
    r.cover.envelope_area = r.cover.union_area = c.particles.area;
    r.cover.envelope_equivalent_diameter = std::sqrt(4.0 * c.particles.area / M_PI);
  } else {
    r.cover = cover_geometry(r.decoration);
  }
  r.mass = host.mass;
  r.inertia = host.inertia;

  const HopperGeometry g(c.hopper, c.obstacle);
  r.capacity = static_cast<int>(pour_sites(g, r.decoration.max_reach, c.simulation.seed).size());
  r.bed_height = g.height_for_area(c.particles.count * c.particles.area / assumed_solid_fraction);

  if (c.contact.stiffness) {
    r.k_c = *c.contact.stiffness;
    r.k_c_reason = "set in the case file";
  } else {
    const double column_weight = assumed_solid_fraction * c.particles.density * r.gravity * r.bed_height *
                                 r.props.equivalent_diameter * c.particles.thickness;
    const double k_weight = column_weight / (2.0 * auto_stiffness_overlap * c.subspheres.diameter);
    const double impact_overlap = auto_stiffness_impact_overlap * c.subspheres.diameter;
    const double k_impact = 0.5 * r.mass * r.gravity * r.props.equivalent_diameter / (impact_overlap * impact_overlap);
    r.k_c = std::max(k_weight, k_impact);
    if (k_weight >= k_impact)
      r.k_c_reason = fmt::format(
          "auto: bed column weight {:.3g} N (phi {} x rho g h, h = {:.3f} m, over d_eq x t) on two contacts "
          "compresses each by {} % of d_s",
          column_weight, assumed_solid_fraction, r.bed_height, 100.0 * auto_stiffness_overlap);
    else
      r.k_c_reason = fmt::format(
          "auto: shallow bed (h = {:.3f} m); one sub-sphere pair stops a host arriving at sqrt(g d_eq) within {} % "
          "of d_s (the bed weight alone would ask {:.4g} N/m)",
          r.bed_height, 100.0 * auto_stiffness_impact_overlap, k_weight);
  }
  r.zeta = damping_ratio_for_restitution(c.contact.restitution);
  r.zeta_wall = r.zeta;

  const SubspheresDef& sd = c.subspheres;
  const bool siphpm = case_model(c) == Model::siphpm;
  if (siphpm) {
    SiphpmParams& p = r.siphpm;
    p.m_p = sd.mass_fraction * r.mass / static_cast<double>(r.decoration.subspheres.size());
    p.k_c = r.k_c;
    p.reaction = sd.restoring_reaction;
    p.integrator = sd.restoring_integrator;
    p.k_r = sd.restoring_stiffness.value_or(auto_restoring_stiffness_factor * r.k_c);
    r.k_r_reason = sd.restoring_stiffness ? "set in the case file"
                                          : fmt::format("auto: {} k_c", auto_restoring_stiffness_factor);
    p.eta_r = sd.restoring_damping.value_or(2.0 * std::sqrt(p.k_r * p.m_p));
    r.eta_r_reason = sd.restoring_damping ? "set in the case file"
                                          : "auto: critical damping of the sub-sphere oscillator, 2 sqrt(k_r m_p)";
  }
  // A spheropolygon face meets another with two contacts, damped per host pair, and a
  // corner at lever arm `reach`.
  TimeStepInputs ts{r.mass,
                    r.inertia,
                    r.decoration.max_reach,
                    spheropolygon ? (r.shape.sides == 0 ? 1 : 2) : std::max(1, r.decoration.per_side),
                    r.k_c,
                    r.zeta,
                    spheropolygon || c.contact.damping == Damping::per_host_pair};
  ts.spheropolygon = spheropolygon;
  if (siphpm) {
    ts.m_p = r.siphpm.m_p;
    ts.k_r = r.siphpm.k_r;
    ts.restoring_binds = r.siphpm.integrator == RestoringIntegrator::explicit_;
  }
  r.limits = time_step_limits(ts);
  if (c.simulation.dt) {
    r.dt = *c.simulation.dt;
    r.dt_reason = fmt::format("set in the case file ({:.3g} of the stability limit {:.3g} s)",
                              r.dt / r.limits.stability_limit, r.limits.stability_limit);
  } else {
    r.dt = r.limits.dt;
    r.dt_reason = "auto: " + r.limits.reason;
  }
  return r;
}

Stepper case_stepper(const ResolvedCase& c) {
  Stepper s;
  s.model = case_model(c.def);
  s.representation = c.def.particles.representation;
  s.dt = c.dt;
  s.contact = {c.k_c, c.k_c, c.zeta, c.zeta_wall, c.def.contact.friction, c.def.contact.damping};
  s.siphpm = c.siphpm;
  // Half a sub-sphere diameter: the fastest whole discharge of the default case (frames
  // off, 2 threads: 91 s, against 110 s at a whole diameter with half the rebuilds and
  // 116 s at a quarter with twice as many). Fewer listed pairs per step outweigh the
  // cheap host-by-host rebuilds. A spheropolygon takes its rounding, the same by default.
  s.neighbor.skin = c.def.particles.representation == Representation::spheropolygon
                        ? c.spheropolygon.rounding
                        : c.decoration.subspheres.front().radius;
  return s;
}

}  // namespace sipdem

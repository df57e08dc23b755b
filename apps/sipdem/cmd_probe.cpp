// sipdem probe: the calibration bench on a case's particle and contact settings (realised
// restitution of face and corner drops, onset of sliding or tipping), as one JSON object on
// stdout or, with --table, a table.
#include <omp.h>

#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "sipdem/scenario/probe.hpp"

namespace sipdem::cli {

namespace {

nlohmann::json settings_json(const ResolvedCase& r) {
  const HopperCase& d = r.def;
  nlohmann::json j = {{"shape", to_string(d.particles.shape)},
                      {"area", d.particles.area},
                      {"representation", to_string(d.particles.representation)},
                      {"rounding", r.spheropolygon.rounding},
                      {"damping", to_string(d.contact.damping)},
                      {"model", to_string(d.subspheres.model)},
                      {"subsphere_diameter", d.subspheres.diameter},
                      {"placement", to_string(d.subspheres.placement)},
                      {"subspheres", r.decoration.subspheres.size()},
                      {"per_side", r.decoration.per_side},
                      {"k_c", r.k_c},
                      {"k_c_reason", r.k_c_reason},
                      {"restitution", d.contact.restitution},
                      {"friction", d.contact.friction},
                      {"wall_friction", d.contact.wall_friction},
                      {"dt", r.dt},
                      {"dt_reason", r.dt_reason},
                      {"approach_speed", probe_approach_speed},
                      {"drop_phases", probe_drop_phases},
                      {"tilt_rate_deg_s", probe_tilt_rate}};
  if (d.particles.shape != ShapeKind::circle) j["sides"] = r.shape.sides;
  return j;
}

nlohmann::json drop_json(const DropResult& r) {
  return {{"restitution", r.restitution},   {"restitution_min", r.restitution_min},
          {"restitution_max", r.restitution_max}, {"spin_after", r.spin_after},
          {"contact_time", r.contact_time}, {"max_pairs", r.max_pairs}};
}

nlohmann::json report_json(const ResolvedCase& c, const ProbeReport& p) {
  return {{"settings", settings_json(c)},
          {"face_restitution", p.face_on_wall.restitution},
          {"corner_restitution", p.corner_on_wall.restitution},
          {"face_restitution_on_copy", p.face_on_copy.restitution},
          {"corner_restitution_on_copy", p.corner_on_copy.restitution},
          {"face_spin_after", p.face_on_wall.spin_after},
          {"corner_spin_after", p.corner_on_wall.spin_after},
          {"face_on_face_onset_deg", p.on_copy.angle_deg},
          {"onset_mode", to_string(p.on_copy.mode)},
          {"face_on_wall_onset_deg", p.on_wall.angle_deg},
          {"face_on_wall_onset_mode", to_string(p.on_wall.mode)},
          {"envelope_area", p.envelope.envelope_area},
          {"envelope_equivalent_diameter", p.envelope.envelope_equivalent_diameter},
          {"union_area", p.envelope.union_area},
          {"spacing_over_ds", p.envelope.spacing_over_ds},
          {"groove_angle_deg", p.envelope.groove_angle * 180.0 / std::numbers::pi},
          {"drops",
           {{"face_on_wall", drop_json(p.face_on_wall)},
            {"corner_on_wall", drop_json(p.corner_on_wall)},
            {"face_on_copy", drop_json(p.face_on_copy)},
            {"corner_on_copy", drop_json(p.corner_on_copy)}}}};
}

void print_table(const ResolvedCase& c, const ProbeReport& p) {
  const HopperCase& d = c.def;
  const std::string shape = shape_name(d.particles);
  if (c.spheropolygon.core.empty())
    fmt::print("probe: {}, A = {:.4g} m^2, model {}, d_s = {:.4g} m ({}), {} sub-spheres, {} damping\n", shape,
               d.particles.area, to_string(d.subspheres.model), d.subspheres.diameter, to_string(d.subspheres.placement),
               c.decoration.subspheres.size(), to_string(d.contact.damping));
  else
    fmt::print("probe: {}, A = {:.4g} m^2, spheropolygon of rounding {:.4g} m\n", shape, d.particles.area,
               c.spheropolygon.rounding);
  fmt::print("  e = {}, mu = {}, wall mu = {}, k_c = {:.4g} N/m, dt = {:.4g} s\n", d.contact.restitution,
             d.contact.friction, d.contact.wall_friction, c.k_c, c.dt);
  fmt::print("  {:<22} {:>12} {:>17} {:>14} {:>6}\n", "drop", "restitution", fmt::format("({} phases)", probe_drop_phases),
             "spin (rad/s)", "pairs");
  const auto drop = [](const char* name, const DropResult& r) {
    fmt::print("  {:<22} {:>12.4f} {:>17} {:>14.3g} {:>6}\n", name, r.restitution,
               fmt::format("{:.3f}-{:.3f}", r.restitution_min, r.restitution_max), r.spin_after, r.max_pairs);
  };
  drop("face on wall", p.face_on_wall);
  drop("corner on wall", p.corner_on_wall);
  drop("face on copy", p.face_on_copy);
  drop("corner on copy", p.corner_on_copy);
  fmt::print("  onset (tilt {} deg/s)    angle (deg)  mode\n", probe_tilt_rate);
  fmt::print("  {:<22} {:>12.2f}  {}\n", "face on fixed copy", p.on_copy.angle_deg, to_string(p.on_copy.mode));
  fmt::print("  {:<22} {:>12.2f}  {}\n", "face on wall", p.on_wall.angle_deg, to_string(p.on_wall.mode));
  const CoverGeometry& g = p.envelope;
  fmt::print("  envelope area {:.6g} m^2 ({:+.1f} % of A), equivalent diameter {:.6g} m; union of the discs {:+.1f} %\n",
             g.envelope_area, 100.0 * (g.envelope_area / d.particles.area - 1.0), g.envelope_equivalent_diameter,
             100.0 * (g.union_area / d.particles.area - 1.0));
  fmt::print("  spacing {:.3f} d_s, groove angle {:.2f} deg\n", g.spacing_over_ds, g.groove_angle * 180.0 / std::numbers::pi);
}

// A mixture probes each species' particle at its nominal area (species_view): one JSON
// object per species in `species`, each named, or a table per species.
int probe_case(const std::string& path, const std::vector<std::string>& sets, bool table) {
  const LoadedCase lc = load_case(path, sets);
  if (!lc.ok()) return report_errors(lc);
  // A probe scene holds one or two hosts: a thread team would cost more than the work.
  omp_set_num_threads(1);
  try {
    const ResolvedCase& c = lc.resolved;
    if (!is_mixture(c.def)) {
      const ProbeReport p = run_probe(c);
      if (table)
        print_table(c, p);
      else
        fmt::print("{}\n", report_json(c, p).dump(2));
      return exit_ok;
    }
    nlohmann::json rows = nlohmann::json::array();
    for (size_t k = 0; k < c.species.size(); ++k) {
      const ResolvedCase view = species_view(c, k);
      const ProbeReport p = run_probe(view);
      if (table) {
        fmt::print("{}species {}:\n", k == 0 ? "" : "\n", c.species[k].name);
        print_table(view, p);
      } else {
        nlohmann::json j = {{"species", c.species[k].name}};
        j.update(report_json(view, p));
        rows.push_back(j);
      }
    }
    if (!table) fmt::print("{}\n", nlohmann::json{{"species", rows}}.dump(2));
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_runtime;
  }
  return exit_ok;
}

}  // namespace

void add_probe_command(CLI::App& app, int& rc) {
  struct Options {
    std::string case_path;
    std::vector<std::string> sets;
    bool table = false;
  };
  auto o = std::make_shared<Options>();
  auto* probe = app.add_subcommand("probe", "measure a case's realised restitution and slide/tip onset");
  probe->add_option("case", o->case_path, "case file (TOML)")->required();
  probe->add_option("--set", o->sets, "override a case key");
  probe->add_flag("--table", o->table, "print a table instead of JSON");
  probe->callback([o, &rc] { rc = probe_case(o->case_path, o->sets, o->table); });
}

}  // namespace sipdem::cli

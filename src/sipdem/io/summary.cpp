#include "sipdem/io/summary.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "sipdem/measure/discharge.hpp"
#include "sipdem/measure/mixing.hpp"
#include "sipdem/scenario/avalanche_stats.hpp"
#include "sipdem/scenario/clogging.hpp"
#include "sipdem/scenario/silo_measures.hpp"

namespace sipdem {

namespace {
nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

// The cover as a neighbour meets it (geometry/cover.hpp); the spacing and groove are null
// for a circle of one disc and for a spheropolygon.
nlohmann::json envelope_json(const ResolvedCase& r) {
  const CoverGeometry& g = r.cover;
  const double area = r.props.area;
  const bool disc = g.per_side == 0;
  const auto unless_disc = [&](double v) { return disc ? nlohmann::json() : nlohmann::json(v); };
  return {{"basis", r.spheropolygon.core.empty() ? "sub-sphere centre polygon dilated by d_s/2, rounded corners"
                                                 : "spheropolygon: core dilated by the rounding, area A"},
          {"area", g.envelope_area},
          {"area_over_nominal", g.envelope_area / area},
          {"equivalent_diameter", g.envelope_equivalent_diameter},
          {"union_area", g.union_area},
          {"union_area_over_nominal", g.union_area / area},
          {"subspheres_per_side", g.per_side},
          {"spacing_over_ds", unless_disc(g.spacing_over_ds)},
          {"groove_angle_deg", unless_disc(g.groove_angle * 180.0 / std::numbers::pi)},
          {"groove_depth_over_ds", unless_disc(g.groove_depth_over_ds)}};
}
}  // namespace

nlohmann::json resolved_inputs_json(const ResolvedCase& r) {
  const HopperCase& c = r.def;
  nlohmann::json j;
  j["simulation"] = {{"seed", c.simulation.seed}, {"dt", r.dt}, {"end_time", c.simulation.end_time},
                     {"threads", c.simulation.threads}, {"skin", r.skin}};
  j["particles"] = {{"shape", to_string(c.particles.shape)}, {"sides", r.shape.sides},
                    {"area", c.particles.area}, {"count", c.particles.count}, {"density", c.particles.density},
                    {"thickness", c.particles.thickness}};
  j["subspheres"] = {{"model", to_string(c.subspheres.model)}, {"diameter", c.subspheres.diameter},
                     {"placement", to_string(c.subspheres.placement)}, {"circle", to_string(c.subspheres.circle)},
                     {"spacing", c.subspheres.spacing}};
  if (c.subspheres.model == Model::siphpm) {
    j["subspheres"]["mass_fraction"] = c.subspheres.mass_fraction;
    j["subspheres"]["restoring_stiffness"] = r.species_springs.front().k_r;
    j["subspheres"]["restoring_damping"] = r.species_springs.front().eta_r;
    j["subspheres"]["restoring_reaction"] = r.siphpm.reaction;
    j["subspheres"]["restoring_integrator"] = to_string(r.siphpm.integrator);
  }
  j["contact"] = {{"stiffness", r.k_c}, {"restitution", c.contact.restitution}, {"friction", c.contact.friction},
                  {"wall_friction", c.contact.wall_friction}, {"damping", to_string(c.contact.damping)}};
  j["hopper"] = {{"width", c.hopper.width}, {"height", c.hopper.height}, {"base_angle", c.hopper.base_angle},
                 {"orifice", c.hopper.orifice}, {"clog_time", c.hopper.clog_time},
                 {"refill", c.hopper.refill}};
  j["outlet"] = {{"bins", c.outlet.bins}, {"band", c.outlet.band}};
  if (c.clogging.unclog != Unclog::none) {
    const CloggingDef& cl = c.clogging;
    j["clogging"] = {{"unclog", to_string(cl.unclog)}, {"detect_time", clog_detect_time(c)},
                     {"avalanches", cl.avalanches}, {"kinetic_energy_threshold", cl.kinetic_energy_threshold}};
    if (cl.unclog == Unclog::blow)
      j["clogging"].update({{"blow_acceleration", cl.blow_acceleration}, {"blow_duration", cl.blow_duration}});
    else
      j["clogging"].update({{"vibrate_amplitude", cl.vibrate_amplitude}, {"vibrate_frequency", cl.vibrate_frequency},
                            {"vibrate_duration", cl.vibrate_duration}, {"vibrate_time", vibrate_time(cl)}});
  }
  if (c.obstacle.shape != ObstacleShape::none)
    j["obstacle"] = {{"shape", to_string(c.obstacle.shape)},
                     {c.obstacle.shape == ObstacleShape::disc ? "diameter" : "length",
                      c.obstacle.shape == ObstacleShape::disc ? c.obstacle.diameter : c.obstacle.length},
                     {"height", c.obstacle.height}};
  j["output"] = {{"dir", c.output.dir}, {"series_interval", c.output.series_interval},
                 {"frame_interval", c.output.frame_interval}};
  return j;
}

namespace {

// The avalanche statistics (scenario/avalanche_stats.hpp); null where too few avalanches.
nlohmann::json clogging_json(const std::vector<Avalanche>& avalanches) {
  const AvalancheStats a = avalanche_stats(avalanches);
  nlohmann::json fit;
  if (a.fit) fit = {{"form", "fraction of avalanches of size >= s = exp(a - decay_constant s)"},
                    {"decay_constant", a.fit->decay_constant}, {"a", a.fit->intercept}, {"r2", a.fit->r2},
                    {"points", a.fit->points}};
  int arches = 0;
  double grains = 0.0;
  for (const Avalanche& v : avalanches)
    if (!v.arch.empty()) ++arches, grains += static_cast<double>(v.arch.size());
  return {{"avalanches", a.count},
          {"mean_avalanche_size", a.count > 0 ? nlohmann::json(a.mean_size) : nlohmann::json()},
          {"mean_avalanche_size_standard_error", optional_number(a.size_standard_error)},
          {"size_distribution_fit", fit},
          {"flow_rate_during_avalanches_particles_per_second", optional_number(a.flow_rate)},
          {"clogging_probability_per_particle", optional_number(a.clogging_probability)},
          {"clogging_probability_estimate", "1 / mean_avalanche_size"},
          {"arches_found", arches},
          {"mean_arch_size", arches > 0 ? nlohmann::json(grains / arches) : nlohmann::json()}};
}

// The outlet profile's band, its samples and the fit of the self-similar form.
nlohmann::json outlet_json(const ResolvedCase& r, const RunResult& res) {
  const OutletBand band = outlet_band(r);
  const auto fit = fit_outlet_profile(outlet_profile(res.outlet, band));
  const double D = band.orifice;
  return {{"form", "-v_y = v0 sqrt(1 - (2x/D)^2)"},
          {"window", r.def.hopper.refill ? "first exit to the end" : "20-80 % discharged"},
          {"band_height", band.height},
          {"band_height_over_d_eq", r.def.outlet.band},
          {"bins", band.bins},
          {"samples", res.outlet.samples},
          {"v0", fit ? nlohmann::json(fit->v0) : nlohmann::json()},
          {"v0_over_sqrt_gD", fit ? nlohmann::json(fit->v0 / std::sqrt(r.gravity * D)) : nlohmann::json()},
          {"r2", fit ? nlohmann::json(fit->r2) : nlohmann::json()},
          {"fitted_bins", fit ? fit->bins : 0}};
}

// The residual heap's two sides (measure/heap.hpp) and their mean.
nlohmann::json heap_json(const ResolvedCase& r, const ResidualHeap& h) {
  const auto side = [](const std::optional<HeapSide>& s) {
    return s ? nlohmann::json{{"angle_deg", s->angle_deg}, {"r2", s->fit.r2}, {"columns", s->fit.points}}
             : nlohmann::json();
  };
  const double d = r.props.equivalent_diameter;
  return {{"angle_left_deg", h.left ? nlohmann::json(h.left->angle_deg) : nlohmann::json()},
          {"angle_right_deg", h.right ? nlohmann::json(h.right->angle_deg) : nlohmann::json()},
          {"angle_mean_deg", h.left && h.right ? nlohmann::json(0.5 * (h.left->angle_deg + h.right->angle_deg))
                                               : nlohmann::json()},
          {"left", side(h.left)},
          {"right", side(h.right)},
          {"column_width", d},
          {"fit_range", {0.5 * r.def.hopper.orifice + heap_orifice_margin * d,
                         0.5 * r.def.hopper.width - heap_wall_margin * d}}};
}

// The mean particle mass of each species over the charge.
std::vector<double> species_mean_masses(const ResolvedCase& r) {
  std::vector<double> sum(r.species.size(), 0.0), n(r.species.size(), 0.0);
  for (int32_t k : r.charge) {
    const HostShape& s = r.shapes[static_cast<size_t>(k)];
    sum[static_cast<size_t>(s.species)] += s.mass;
    n[static_cast<size_t>(s.species)] += 1.0;
  }
  for (size_t k = 0; k < sum.size(); ++k) sum[k] = n[k] > 0.0 ? sum[k] / n[k] : 0.0;
  return sum;
}

// Mass per second of a discharge of `rate` particles per second: M rate for one shape, else
// each species' rate (species_flow_rates) times its mean particle mass.
double mass_flow_rate(const ResolvedCase& r, const RunResult& res, double rate) {
  if (r.shapes.size() == 1) return rate * r.mass;
  const std::vector<double> m = species_mean_masses(r);
  const std::vector<double> each = species_flow_rates(res.exit_times, res.exit_species, m.size(), res.inserted);
  double sum = 0.0;
  for (size_t k = 0; k < each.size(); ++k) sum += each[k] * m[k];
  return sum;
}

// Each species of a mixture: its definition, counts and flow rate (species_flow_rates).
nlohmann::json species_json(const ResolvedCase& r, const RunResult& res) {
  const size_t n = r.species.size();
  const std::vector<int> discharged = species_counts(res.exit_species, n);
  const std::vector<double> rate = species_flow_rates(res.exit_times, res.exit_species, n, res.inserted);
  std::vector<int> poured(n, 0);
  for (size_t k = 0; k < static_cast<size_t>(res.inserted) && k < r.charge.size(); ++k)
    ++poured[static_cast<size_t>(r.shapes[static_cast<size_t>(r.charge[k])].species)];
  nlohmann::json out = nlohmann::json::array();
  for (size_t k = 0; k < n; ++k) {
    const SpeciesDef& s = r.species[k];
    out.push_back({{"name", s.name},
                   {"shape", shape_name(s.particles)},
                   {"area", s.particles.area},
                   {"density", s.particles.density},
                   {"friction", s.friction},
                   {"size_distribution", to_string(s.size_distribution)},
                   {"spread", s.spread},
                   {"inserted", poured[k]},
                   {"discharged", discharged[k]},
                   {"flow_rate_particles_per_second", rate.empty() ? nlohmann::json() : nlohmann::json(rate[k])}});
    if (!r.species_springs.empty()) {  // siphpm: the restoring spring of its particle at the nominal area
      const RestoringSpring& sp = r.species_springs[k];
      out.back()["restoring"] = {{"subsphere_mass", sp.m_p},
                                 {"stiffness", sp.k_r},
                                 {"damping", sp.eta_r},
                                 {"period", 2.0 * M_PI * std::sqrt(sp.m_p / sp.k_r)}};
    }
  }
  return out;
}

}  // namespace

RunInfo run_info(double wall_seconds, const ThreadChoice& threads, int subspheres_at_start) {
  return RunInfo{wall_seconds, threads.threads, subspheres_at_start, threads.automatic, threads.cores,
                 threads.steps_on_one, threads.steps_on_cores};
}

nlohmann::json summary_json(const ResolvedCase& r, const RunResult& res, const RunInfo& info) {
  nlohmann::json j;
  j["inputs"] = resolved_inputs_json(r);
  j["model"] = to_string(case_model(r.def));
  j["representation"] = to_string(r.def.particles.representation);
  j["dt"] = r.dt;
  j["dt_reason"] = r.dt_reason;
  j["skin_reason"] = r.skin_reason;
  j["dt_limits"] = {{"contact_time", r.limits.contact_time}, {"contact_limit", r.limits.contact_limit},
                    {"stiffest_mode_limit", r.limits.stiffest_limit}, {"damped_limit", r.limits.damped_limit},
                    {"stability_limit", r.limits.stability_limit}, {"stability_mode", r.limits.stability_mode}};
  j["stiffness"] = r.k_c;
  j["stiffness_reason"] = r.k_c_reason;
  j["damping_ratio"] = r.zeta;
  j["shape"] = {{"sides", r.props.sides},
                {"area", r.props.area},
                {"circumradius", r.props.circumradius},
                {"side", r.props.side},
                {"perimeter", r.props.perimeter},
                {"equivalent_diameter", r.props.equivalent_diameter},
                {"hydraulic_diameter", r.props.hydraulic_diameter},
                {"roundness", r.props.roundness},
                {"aspect_ratio", r.props.aspect_ratio},
                {"convexity", r.props.convexity},
                {"circularity", r.props.circularity},
                {"mass", r.mass},
                {"moment_of_inertia", r.inertia},
                {"subspheres_per_particle", r.decoration.subspheres.size()}};
  j["particles"]["envelope"] = envelope_json(r);
  j["steps"] = res.steps;
  j["simulated_time"] = res.t_end;
  j["opening_time"] = res.t_open >= 0.0 ? nlohmann::json(res.t_open) : nlohmann::json();
  j["wall_seconds"] = info.wall_seconds;
  j["performance"] = {{"subsphere_steps_per_second", info.wall_seconds > 0 ? res.subsphere_steps / info.wall_seconds : 0.0},
                      {"subsphere_steps", res.subsphere_steps},
                      {"threads", info.threads},
                      {"subspheres_at_start", info.subspheres_at_start},
                      {"neighbor_list_builds", res.neighbor_builds}};
  if (info.threads_chosen)
    j["performance"]["steps_by_thread_count"] = {{"1", info.steps_on_one}, {std::to_string(info.cores), info.steps_on_cores}};
  const int total = res.inserted;
  const auto fit = fit_flow_rate(res.exit_times, total);
  j["flow_rate_particles_per_second"] = fit ? nlohmann::json(fit->particles_per_second) : nlohmann::json();
  // Mass per second per metre of depth: M / t per particle.
  j["flow_rate_kg_per_second_per_metre"] =
      fit ? nlohmann::json(mass_flow_rate(r, res, fit->particles_per_second) / r.def.particles.thickness)
          : nlohmann::json();
  j["flow_rate_fit"] = {{"from_fraction", steady_fraction_lo}, {"to_fraction", steady_fraction_hi}, {"points", fit ? fit->points : 0}};
  j["discharge_time"] = res.exit_times.empty() ? nlohmann::json() : nlohmann::json(res.exit_times.back());
  j["time_to_50_percent"] = optional_number(time_to_fraction(res.exit_times, total, 0.5));
  j["time_to_90_percent"] = optional_number(time_to_fraction(res.exit_times, total, 0.9));
  j["clogged"] = res.clogged;
  j["stop_reason"] = res.stop_reason;
  j["counts"] = {{"inserted", res.inserted}, {"discharged", res.discharged}, {"in_bed", res.in_bed},
                 {"reinserted", res.reinserted}};
  j["discharged_fraction"] = total > 0 ? static_cast<double>(res.discharged) / total : 0.0;
  j["voidage_at_opening"] = res.voidage_at_opening;
  // The same bed with A_env per particle in place of A: 1 - (1 - voidage) A_env / A.
  j["envelope_voidage_at_opening"] =
      res.t_open >= 0.0 ? nlohmann::json(1.0 - (1.0 - res.voidage_at_opening) * r.cover.envelope_area / r.props.area)
                        : nlohmann::json();
  j["rms_speed_at_opening"] = res.settle_rms_speed;
  j["max_overlap_over_ds"] = res.max_overlap_ds;
  j["fingerprint"] = fmt::format("{:016x}", res.fingerprint);
  if (r.def.subspheres.model == Model::siphpm) {
    const SiphpmParams& p = r.siphpm;
    const RestoringSpring& sp = r.species_springs.front();  // a mixture's species list their own
    j["restoring"] = {{"mass_fraction", r.def.subspheres.mass_fraction},
                      {"subsphere_mass", sp.m_p},
                      {"stiffness", sp.k_r},
                      {"stiffness_reason", r.k_r_reason},
                      {"damping", sp.eta_r},
                      {"damping_reason", r.eta_r_reason},
                      {"reaction", p.reaction},
                      {"integrator", to_string(p.integrator)},
                      {"period", r.limits.restoring_period},
                      {"explicit_limit", r.limits.restoring_limit}};
    j["max_dzeta_over_ds"] = res.max_dzeta_ds;
  }
  if (r.def.clogging.unclog != Unclog::none) j["clogging"] = clogging_json(res.avalanches);
  j["outlet"] = outlet_json(r, res);
  if (measures_heap(r.def)) j["heap"] = heap_json(r, res.heap);
  if (is_mixture(r.def)) j["species"] = species_json(r, res);
  j["dt_limited_by"] = r.limits.reason;
  return j;
}

}  // namespace sipdem

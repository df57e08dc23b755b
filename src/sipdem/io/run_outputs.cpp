#include "sipdem/io/run_outputs.hpp"

#include <cmath>

#include <fmt/format.h>

#include "sipdem/io/avalanche_table.hpp"
#include "sipdem/io/outlet_table.hpp"
#include "sipdem/scenario/silo_measures.hpp"

namespace sipdem {

namespace {

// The length recorded for `name` in a checkpoint's marks; none for a fresh run, or for a
// file newer than the checkpoint's format (it is written afresh).
std::optional<uint64_t> mark_of(const std::vector<OutputMark>* marks, const std::string& name) {
  if (marks == nullptr) return std::nullopt;
  for (const OutputMark& m : *marks)
    if (m.name == name) return m.bytes;
  return std::nullopt;
}

const std::string& made(const std::string& dir) {
  make_output_dir(dir);
  return dir;
}

// outlet_profile.csv and its plot outlet_profile.svg.
void write_outlet_profile(const std::string& dir, const ResolvedCase& r, const RunResult& res) {
  const std::vector<OutletBin> profile = outlet_profile(res.outlet, outlet_band(r));
  const auto fit = fit_outlet_profile(profile);
  write_file_atomically(dir + "/outlet_profile.csv", outlet_profile_csv(profile, fit));
  const std::string title =
      fit ? fmt::format("outlet profile, {} samples: v0 = {:.3g} m/s = {:.3f} sqrt(gD), R^2 = {:.3f}",
                        res.outlet.samples, fit->v0, fit->v0 / std::sqrt(r.gravity * r.def.hopper.orifice), fit->r2)
          : fmt::format("outlet profile, {} samples: no fit", res.outlet.samples);
  write_file_atomically(dir + "/outlet_profile.svg", outlet_profile_svg(profile, fit, title));
}

}  // namespace

std::string series_csv_row(const SeriesRow& s) {
  return fmt::format("{:.6f},{},{:.9g},{},{},{:.6g},{:.6f},{},{},{:.6g},{:.6g},{:.6f},{:.6f},{:.6f},{}", s.t,
                     to_string(s.phase), s.kinetic_energy, s.contacts, s.wall_contacts, s.max_overlap_ds, s.voidage,
                     s.in_bed, s.discharged, s.max_dzeta_ds, s.mean_dzeta_ds, s.orifice_voidage, s.envelope_voidage,
                     s.envelope_orifice_voidage, s.reinserted) +
         (s.mixing_index ? fmt::format(",{:.6f}", *s.mixing_index) : "");
}

std::string discharge_csv_row(const ExitEvent& e) {
  std::string row = fmt::format("{:.6f},{},{:.9g},{:.6f}", e.t, e.discharged, e.mass, e.fraction);
  for (int n : e.species_discharged) row += fmt::format(",{}", n);
  return row;
}

namespace {
// A mixture's columns of discharge.csv: one per species, named after it, and their zeros.
std::string species_columns(const ResolvedCase& r, const std::string& prefix) {
  std::string s;
  if (is_mixture(r.def))
    for (const SpeciesDef& sp : r.species) s += "," + prefix + sp.name;
  return s;
}
std::string species_zeros(const ResolvedCase& r) {
  std::string s;
  if (is_mixture(r.def))
    for (size_t k = 0; k < r.species.size(); ++k) s += ",0";
  return s;
}
}  // namespace

RunOutputs::RunOutputs(const std::string& dir, const ResolvedCase& r, const std::vector<OutputMark>* resumed)
    : dir_(made(dir)),
      frame_interval_(r.def.output.frame_interval),
      series_(dir + "/series.csv",
              "t,phase,kinetic_energy,contacts,wall_contacts,max_overlap_over_ds,voidage,in_bed,discharged,"
              "max_dzeta_over_ds,mean_dzeta_over_ds,orifice_voidage,envelope_voidage,envelope_orifice_voidage,reinserted" +
                  std::string(is_mixture(r.def) ? ",mixing_index" : ""),
              mark_of(resumed, "series.csv")),
      discharge_(dir + "/discharge.csv", "t,discharged,discharged_mass,fraction" + species_columns(r, "discharged_"),
                 mark_of(resumed, "discharge.csv")),
      frames_(dir, r) {
  if (resumed == nullptr) discharge_.row("0,0,0,0" + species_zeros(r));
  if (resumed == nullptr && !r.case_text.empty()) write_file_atomically(dir + "/case.toml", r.case_text);
}

void RunOutputs::attach(RunCallbacks& cb) {
  cb.series = [this, next = cb.series](const SeriesRow& s) {
    series_.row(series_csv_row(s));
    if (next) next(s);
  };
  cb.exit = [this, next = cb.exit](const ExitEvent& e) {
    discharge_.row(discharge_csv_row(e));
    if (next) next(e);
  };
  cb.frame = [this](const World& w, const FrameInfo& f) { frames_.write(w, f); };
}

std::vector<OutputMark> RunOutputs::sync() {
  return {{"series.csv", series_.sync()}, {"discharge.csv", discharge_.sync()}};
}

nlohmann::json RunOutputs::finish(const ResolvedCase& r, const RunResult& res, const RunInfo& info, int& averaged) {
  series_.close();
  discharge_.close();
  averaged = frame_interval_ > 0.0 ? frames_.finish() : 0;
  if (r.def.clogging.unclog != Unclog::none) write_clogging_outputs(dir_, res);
  write_outlet_profile(dir_, r, res);
  nlohmann::json summary = summary_json(r, res, info);  // last: a complete summary.json marks a finished run
  write_file_atomically(dir_ + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace sipdem

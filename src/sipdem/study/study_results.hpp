#pragma once
// The results of a study: one case's numbers read back from its run outputs
// (summary.json, series.csv), and their aggregation into one row per (configuration,
// shape, base angle, orifice) with means and standard deviations over the seeds, written as summary.csv
// and summary.md.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sipdem::study {

// True when summary.json is a complete run summary. run writes it last, atomically, so
// a complete one means the case finished; a killed case leaves none (or a stale temp).
bool summary_is_complete(const nlohmann::json& summary);

// Mean of a series.csv column over the rows of steady discharge: discharged fraction
// (discharged / (discharged + in_bed)) in [lo, hi]. Empty if the column is absent or no
// row is in the window.
std::optional<double> steady_mean(const std::string& series_csv, const std::string& column, double lo = 0.2,
                                  double hi = 0.8);
// The column's value in the last row before the orifice opened (phase != discharge).
std::optional<double> value_at_opening(const std::string& series_csv, const std::string& column);

struct CaseResult {
  std::string configuration;  // fidelity study only
  std::string shape;
  int sides = 0;                   // 0 = circle
  double roundness = 0.0;          // 4 pi A / P^2
  double base_angle = 0.0;         // degrees
  double orifice = 0.0;            // m
  double equivalent_diameter = 0.0;  // d_eq, m
  double density = 0.0;            // kg/m^3
  std::optional<double> flow_particles;  // particles/s, fit of the 20-80 % discharge
  std::optional<double> flow_kg;         // kg/s per metre of depth
  std::optional<double> t50, t90;        // s since opening
  bool clogged = false;
  double voidage_at_opening = 0.0;
  std::optional<double> voidage_steady;
  std::optional<double> orifice_voidage_at_opening, orifice_voidage_steady;  // if series.csv has the column
  // The same four on the envelope basis (series.csv envelope_voidage, envelope_orifice_voidage).
  std::optional<double> envelope_voidage_at_opening, envelope_voidage_steady;
  std::optional<double> envelope_orifice_voidage_at_opening, envelope_orifice_voidage_steady;
};

// One case from its summary.json and series.csv texts (`shape` is the study's name for it).
CaseResult case_result(const std::string& configuration, const std::string& shape, const nlohmann::json& summary, const std::string& series_csv);

struct Stat {
  std::optional<double> mean, sd;  // sd: sample standard deviation, from 2 values up
  int n = 0;
};
Stat stat_of(const std::vector<std::optional<double>>& values);

struct StudyRow {
  std::string configuration;
  std::string shape;
  int sides = 0;
  double roundness = 0.0, base_angle = 0.0, orifice = 0.0, equivalent_diameter = 0.0, density = 0.0;
  int repeats = 0, clogs = 0;
  Stat flow_particles, flow_kg, t50, t90, voidage_at_opening, voidage_steady, orifice_voidage_at_opening,
      orifice_voidage_steady, envelope_voidage_at_opening, envelope_voidage_steady,
      envelope_orifice_voidage_at_opening, envelope_orifice_voidage_steady;
};

// Groups cases by (configuration, shape, base angle, orifice), keeping the order of first
// appearance.
std::vector<StudyRow> aggregate(const std::vector<CaseResult>& cases);

// summary.csv: its header line (without the newline) and one row's cells, for tables
// that add columns on either side.
std::string summary_csv_header();
std::string summary_csv_cells(const StudyRow& r);
std::string summary_csv(const std::vector<StudyRow>& rows);
std::string summary_markdown(const std::vector<StudyRow>& rows);

}  // namespace sipdem::study

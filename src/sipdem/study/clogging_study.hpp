#pragma once
// The results of `sipdem study clogging`: each case's avalanche sizes (avalanches.csv), pooled
// per (shape, orifice) into the mean avalanche size <s> with its standard error, the fits of
// <s>(D/d_eq) per shape (clogging_fits.hpp), and the table, JSON, plot and report of them.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sipdem/io/svg_plot.hpp"

namespace sipdem::study {

struct CloggingCase {
  std::string shape;
  int sides = 0;
  double orifice = 0.0, equivalent_diameter = 0.0;  // D, d_eq, m
  int seed = 1;
  std::vector<double> sizes;  // of each avalanche, particles
};

// One case from its summary.json (for d_eq) and avalanches.csv texts.
CloggingCase clogging_case(const std::string& shape, int sides, double orifice, int seed,
                           const nlohmann::json& summary, const std::string& avalanches_csv);

struct SizeStat {
  int avalanches = 0;
  double mean = 0.0;                  // <s>; 0 without avalanches
  std::optional<double> standard_error;  // sd / sqrt(n), from 2 avalanches up
};
SizeStat size_stat(const std::vector<double>& sizes);

struct CloggingRow {
  std::string shape;
  int sides = 0;
  double orifice = 0.0, equivalent_diameter = 0.0;
  int repeats = 0;
  SizeStat size;  // over the avalanches of all its seeds
};

// Groups cases by (shape, orifice), keeping the order of first appearance.
std::vector<CloggingRow> aggregate_clogging(const std::vector<CloggingCase>& cases);

// clogging.csv: a row per case (level "case") and per (shape, orifice) (level "mean").
std::string clogging_csv(const std::vector<CloggingCase>& cases, const std::vector<CloggingRow>& rows);
// clogging.json: per shape its points and both fits (null where too few widths).
nlohmann::json clogging_fits_json(const std::vector<CloggingRow>& rows);
// <s> against D/d_eq per shape, log y, with both fits drawn over the widths.
Plot clogging_plot(const std::vector<CloggingRow>& rows);
// The report's body: the table of <s> and the fits side by side.
std::string clogging_markdown(const std::vector<CloggingRow>& rows);

}  // namespace sipdem::study

#pragma once
// The results of `sipdem study profiles`: each case's outlet profile (outlet_profile.csv)
// and the fit of the self-similar form -v_y = v0 (1 - (2x/D)^2)^(1/2) (summary.json
// `outlet`), collapsed as v/v0 against 2x/D (Janda et al., PRL 108, 248001 (2012)), with
// the table, JSON, plots and report of them.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sipdem/io/svg_plot.hpp"

namespace sipdem::study {

struct ProfilePoint {
  double two_x_over_D = 0.0;  // bin centre, 2x/D in (-1, 1)
  double v_over_v0 = 0.0;     // -v_y / v0
};

struct ProfileCase {
  std::string shape;
  double orifice = 0.0, equivalent_diameter = 0.0;  // D, d_eq, m
  int seed = 1;
  std::optional<double> v0, v0_over_sqrt_gD, r2;    // empty without a fit
  std::vector<ProfilePoint> points;                  // the bins with a velocity; empty without a fit
};

// One case from its summary.json and outlet_profile.csv texts.
ProfileCase profile_case(const std::string& shape, double orifice, int seed, const nlohmann::json& summary,
                         const std::string& outlet_profile_csv);

// The self-similar form's shape (1 - u^2)^(1/2) at u = 2x/D, 0 for |u| >= 1.
double self_similar_curve(double u);

// profiles.csv: a row per (case, bin) with the case's D, D/d_eq, v0, v0/sqrt(gD) and r2.
std::string profiles_csv(const std::vector<ProfileCase>& cases);
// profiles.json: the form and, per case, its fit and collapsed points.
nlohmann::json profiles_json(const std::vector<ProfileCase>& cases);
// v/v0 against 2x/D of every case, with the self-similar curve over them.
Plot collapsed_profiles_plot(const std::vector<ProfileCase>& cases);
// v0/sqrt(gD) against D/d_eq, a series per shape.
Plot centre_speed_plot(const std::vector<ProfileCase>& cases);
// The report's body: the table of the fits.
std::string profiles_markdown(const std::vector<ProfileCase>& cases);

}  // namespace sipdem::study

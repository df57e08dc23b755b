#include "sipdem/study/profiles_study.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

namespace sipdem::study {

namespace {

std::optional<double> opt(const nlohmann::json& j) {
  return j.is_number() ? std::optional<double>(j.get<double>()) : std::nullopt;
}

std::string cell(const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : ""; }

std::vector<std::string> shape_names(const std::vector<ProfileCase>& cases) {
  std::vector<std::string> out;
  for (const ProfileCase& c : cases)
    if (std::find(out.begin(), out.end(), c.shape) == out.end()) out.push_back(c.shape);
  return out;
}

std::string case_label(const ProfileCase& c) {
  return fmt::format("{} D/d = {:.3g}, seed {}", c.shape, c.orifice / c.equivalent_diameter, c.seed);
}

}  // namespace

double self_similar_curve(double u) { return std::abs(u) < 1.0 ? std::sqrt(1.0 - u * u) : 0.0; }

ProfileCase profile_case(const std::string& shape, double orifice, int seed, const nlohmann::json& summary,
                         const std::string& outlet_profile_csv) {
  ProfileCase c{shape, orifice, summary["shape"]["equivalent_diameter"].get<double>(), seed, {}, {}, {}, {}};
  const nlohmann::json& outlet = summary["outlet"];
  c.v0 = opt(outlet["v0"]);
  c.v0_over_sqrt_gD = opt(outlet["v0_over_sqrt_gD"]);
  c.r2 = opt(outlet["r2"]);
  if (!c.v0 || !(*c.v0 > 0.0)) return c;
  // x_over_D,v_y,...: the bins with a velocity (an empty v_y cell: no solid ever in the bin).
  std::istringstream in(outlet_profile_csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string x, v;
    if (!std::getline(cells, x, ',') || !std::getline(cells, v, ',') || v.empty()) continue;
    c.points.push_back({2.0 * std::stod(x), -std::stod(v) / *c.v0});
  }
  return c;
}

std::string profiles_csv(const std::vector<ProfileCase>& cases) {
  std::string out = "shape,orifice,equivalent_diameter,D_over_d,seed,v0,v0_over_sqrt_gD,r2,two_x_over_D,v_over_v0,self_similar\n";
  for (const ProfileCase& c : cases) {
    const std::string head = fmt::format("{},{:.6g},{:.6g},{:.6g},{},{},{},{}", c.shape, c.orifice, c.equivalent_diameter,
                                         c.orifice / c.equivalent_diameter, c.seed, cell(c.v0), cell(c.v0_over_sqrt_gD),
                                         cell(c.r2));
    if (c.points.empty()) out += head + ",,,\n";
    for (const ProfilePoint& p : c.points)
      out += fmt::format("{},{:.6g},{:.6g},{:.6g}\n", head, p.two_x_over_D, p.v_over_v0, self_similar_curve(p.two_x_over_D));
  }
  return out;
}

nlohmann::json profiles_json(const std::vector<ProfileCase>& cases) {
  const auto number = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json list = nlohmann::json::array();
  for (const ProfileCase& c : cases) {
    nlohmann::json points = nlohmann::json::array();
    for (const ProfilePoint& p : c.points) points.push_back({{"two_x_over_D", p.two_x_over_D}, {"v_over_v0", p.v_over_v0}});
    list.push_back({{"shape", c.shape},
                    {"orifice", c.orifice},
                    {"equivalent_diameter", c.equivalent_diameter},
                    {"D_over_d", c.orifice / c.equivalent_diameter},
                    {"seed", c.seed},
                    {"v0", number(c.v0)},
                    {"v0_over_sqrt_gD", number(c.v0_over_sqrt_gD)},
                    {"r2", number(c.r2)},
                    {"points", points}});
  }
  return {{"form", "v/v0 = (1 - (2x/D)^2)^(1/2), v = -v_y"},
          {"fit", "least squares of v0 over the bins of each case's outlet profile (summary.json outlet)"},
          {"cases", list}};
}

Plot collapsed_profiles_plot(const std::vector<ProfileCase>& cases) {
  Plot p;
  p.title = "Outlet velocity profiles, collapsed";
  p.x_label = "2x / D";
  p.y_label = "v / v0";
  for (size_t k = 0; k < cases.size(); ++k) {
    const ProfileCase& c = cases[k];
    PlotSeries s{fmt::format("series-{}-D{:g}-s{}", c.shape, c.orifice * 1e3, c.seed), case_label(c), {}, {},
                 PlotStyle::points, series_colour(k)};
    for (const ProfilePoint& q : c.points) {
      s.x.push_back(q.two_x_over_D);
      s.y.push_back(q.v_over_v0);
    }
    p.series.push_back(s);
  }
  PlotSeries curve{"series-self-similar", "(1 - (2x/D)^2)^(1/2)", {}, {}, PlotStyle::line, "#000000"};
  for (int i = 0; i <= 100; ++i) {
    const double u = -1.0 + i / 50.0;
    curve.x.push_back(u);
    curve.y.push_back(self_similar_curve(u));
  }
  p.series.push_back(curve);
  return p;
}

Plot centre_speed_plot(const std::vector<ProfileCase>& cases) {
  Plot p;
  p.title = "Centre speed of the outflow against outlet width";
  p.x_label = "D / d_eq";
  p.y_label = "v0 / sqrt(g D)";
  const std::vector<std::string> shapes = shape_names(cases);
  for (size_t k = 0; k < shapes.size(); ++k) {
    PlotSeries s{"series-" + shapes[k], shapes[k], {}, {}, PlotStyle::points, series_colour(k)};
    for (const ProfileCase& c : cases)
      if (c.shape == shapes[k] && c.v0_over_sqrt_gD) {
        s.x.push_back(c.orifice / c.equivalent_diameter);
        s.y.push_back(*c.v0_over_sqrt_gD);
      }
    p.series.push_back(s);
  }
  return p;
}

std::string profiles_markdown(const std::vector<ProfileCase>& cases) {
  std::string md =
      "Fit of the self-similar form -v_y = v0 (1 - (2x/D)^2)^(1/2) to each case's time-averaged outlet profile "
      "(outlet_profile.csv of the case), R^2 of the fit, and the collapsed profile's value at the centre "
      "(mean v/v0 of the bins with |2x/D| < 0.25).\n\n"
      "| shape | D (mm) | D/d_eq | seed | v0 (m/s) | v0/sqrt(gD) | R^2 | v/v0 at the centre |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const ProfileCase& c : cases) {
    double sum = 0.0;
    int n = 0;
    for (const ProfilePoint& q : c.points)
      if (std::abs(q.two_x_over_D) < 0.25) {
        sum += q.v_over_v0;
        ++n;
      }
    md += fmt::format("| {} | {:.3f} | {:.3f} | {} | {} | {} | {} | {} |\n", c.shape, c.orifice * 1e3,
                      c.orifice / c.equivalent_diameter, c.seed, c.v0 ? fmt::format("{:.4g}", *c.v0) : "-",
                      c.v0_over_sqrt_gD ? fmt::format("{:.4g}", *c.v0_over_sqrt_gD) : "-",
                      c.r2 ? fmt::format("{:.4f}", *c.r2) : "-", n > 0 ? fmt::format("{:.3f}", sum / n) : "-");
  }
  md += "\nJanda et al. (PRL 108, 248001, 2012) find the profiles of discs collapse on the form at every width, "
        "with v0/sqrt(gD) nearly constant. Plots: profiles.svg (collapsed profiles), profiles_v0.svg "
        "(v0/sqrt(gD) against D/d_eq).\n";
  return md;
}

}  // namespace sipdem::study

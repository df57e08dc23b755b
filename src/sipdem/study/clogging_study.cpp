#include "sipdem/study/clogging_study.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "sipdem/study/clogging_fits.hpp"

namespace sipdem::study {

namespace {

std::string cell(const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : ""; }

std::vector<std::string> shape_names(const std::vector<CloggingRow>& rows) {
  std::vector<std::string> out;
  for (const CloggingRow& r : rows)
    if (std::find(out.begin(), out.end(), r.shape) == out.end()) out.push_back(r.shape);
  return out;
}

// The shape's points with at least one avalanche of positive mean size (log <s> exists).
std::vector<SizePoint> size_points(const std::vector<CloggingRow>& rows, const std::string& shape) {
  std::vector<SizePoint> out;
  for (const CloggingRow& r : rows)
    if (r.shape == shape && r.size.avalanches > 0 && r.size.mean > 0.0)
      out.push_back({r.orifice / r.equivalent_diameter, r.size.mean});
  return out;
}

}  // namespace

CloggingCase clogging_case(const std::string& shape, int sides, double orifice, int seed,
                           const nlohmann::json& summary, const std::string& avalanches_csv) {
  CloggingCase c{shape, sides, orifice, summary["shape"]["equivalent_diameter"].get<double>(), seed, {}};
  std::istringstream in(avalanches_csv);
  std::string line;
  std::getline(in, line);  // header: index,start,end,size,...
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream cells(line);
    std::string value;
    for (int k = 0; k < 4; ++k) std::getline(cells, value, ',');
    c.sizes.push_back(std::stod(value));
  }
  return c;
}

SizeStat size_stat(const std::vector<double>& sizes) {
  SizeStat s;
  s.avalanches = static_cast<int>(sizes.size());
  if (sizes.empty()) return s;
  const double n = static_cast<double>(sizes.size());
  for (double v : sizes) s.mean += v / n;
  if (sizes.size() >= 2) {
    double ss = 0.0;
    for (double v : sizes) ss += (v - s.mean) * (v - s.mean);
    s.standard_error = std::sqrt(ss / (n - 1.0) / n);
  }
  return s;
}

std::vector<CloggingRow> aggregate_clogging(const std::vector<CloggingCase>& cases) {
  std::vector<CloggingRow> rows;
  std::vector<std::vector<double>> sizes;
  for (const CloggingCase& c : cases) {
    auto it = std::find_if(rows.begin(), rows.end(),
                           [&](const CloggingRow& r) { return r.shape == c.shape && r.orifice == c.orifice; });
    if (it == rows.end()) {
      rows.push_back({c.shape, c.sides, c.orifice, c.equivalent_diameter, 0, {}});
      sizes.emplace_back();
      it = rows.end() - 1;
    }
    ++it->repeats;
    auto& pooled = sizes[static_cast<size_t>(it - rows.begin())];
    pooled.insert(pooled.end(), c.sizes.begin(), c.sizes.end());
  }
  for (size_t i = 0; i < rows.size(); ++i) rows[i].size = size_stat(sizes[i]);
  return rows;
}

std::string clogging_csv(const std::vector<CloggingCase>& cases, const std::vector<CloggingRow>& rows) {
  std::string out =
      "level,shape,sides,orifice,equivalent_diameter,D_over_d,seed,repeats,avalanches,mean_avalanche_size,"
      "mean_avalanche_size_standard_error\n";
  for (const CloggingCase& c : cases) {
    const SizeStat s = size_stat(c.sizes);
    out += fmt::format("case,{},{},{:.6g},{:.6g},{:.6g},{},1,{},{},{}\n", c.shape, c.sides, c.orifice,
                       c.equivalent_diameter, c.orifice / c.equivalent_diameter, c.seed, s.avalanches,
                       s.avalanches > 0 ? fmt::format("{:.6g}", s.mean) : "", cell(s.standard_error));
  }
  for (const CloggingRow& r : rows)
    out += fmt::format("mean,{},{},{:.6g},{:.6g},{:.6g},,{},{},{},{}\n", r.shape, r.sides, r.orifice,
                       r.equivalent_diameter, r.orifice / r.equivalent_diameter, r.repeats, r.size.avalanches,
                       r.size.avalanches > 0 ? fmt::format("{:.6g}", r.size.mean) : "", cell(r.size.standard_error));
  return out;
}

nlohmann::json clogging_fits_json(const std::vector<CloggingRow>& rows) {
  nlohmann::json shapes = nlohmann::json::array();
  for (const std::string& shape : shape_names(rows)) {
    const std::vector<SizePoint> pts = size_points(rows, shape);
    nlohmann::json points = nlohmann::json::array();
    for (const SizePoint& p : pts) points.push_back({{"D_over_d", p.x}, {"mean_avalanche_size", p.mean}});
    nlohmann::json exp_fit, power_fit;
    if (const auto f = fit_exponential_square(pts))
      exp_fit = {{"A", f->A},
                 {"B", f->B},
                 {"rms_log_residual", f->rms_log_residual},
                 {"spare_widths", spare_widths(pts, kExponentialSquareParameters)}};
    if (const auto f = fit_power_divergence(pts))
      power_fit = {{"C", f->C},
                   {"D_c_over_d", f->x_c},
                   {"gamma", f->gamma},
                   {"rms_log_residual", f->rms_log_residual},
                   {"spare_widths", spare_widths(pts, kPowerDivergenceParameters)}};
    shapes.push_back({{"shape", shape}, {"points", points}, {"exponential_square", exp_fit}, {"power_divergence", power_fit}});
  }
  return {{"exponential_square_form", "<s> = A exp(B (D/d)^2)"},
          {"power_divergence_form", "<s> = C / (D_c/d - D/d)^gamma"},
          {"fit", "least squares on ln <s>; D_c by nested grid scans above the widest D/d"},
          {"shapes", shapes}};
}

Plot clogging_plot(const std::vector<CloggingRow>& rows) {
  Plot p;
  p.title = "Mean avalanche size against outlet width";
  p.x_label = "D / d_eq";
  p.y_label = "<s> (particles)";
  p.log_y = true;
  p.legend_left = true;
  const std::vector<std::string> shapes = shape_names(rows);
  for (size_t k = 0; k < shapes.size(); ++k) {
    const std::string& colour = series_colour(k);
    const std::vector<SizePoint> pts = size_points(rows, shapes[k]);
    PlotSeries data{"series-" + shapes[k], shapes[k], {}, {}, PlotStyle::points, colour};
    for (const SizePoint& q : pts) {
      data.x.push_back(q.x);
      data.y.push_back(q.mean);
    }
    p.series.push_back(data);
    if (pts.empty()) continue;
    const auto range = std::minmax_element(data.x.begin(), data.x.end());
    const double lo = *range.first, hi = *range.second;
    const auto curve = [&](const std::string& id, const std::string& label, auto size) {
      PlotSeries s{id, label, {}, {}, PlotStyle::line, colour};
      for (int i = 0; i <= 50; ++i) {
        const double x = lo + (hi - lo) * i / 50.0;
        s.x.push_back(x);
        s.y.push_back(size(x));
      }
      p.series.push_back(s);
    };
    if (const auto f = fit_exponential_square(pts))
      curve("series-" + shapes[k] + "-exponential", shapes[k] + ": A exp(B x^2)",
            [&](double x) { return exponential_square_size(*f, x); });
    if (const auto f = fit_power_divergence(pts))
      curve("series-" + shapes[k] + "-power", shapes[k] + ": C / (x_c - x)^gamma",
            [&](double x) { return power_divergence_size(*f, x); });
  }
  return p;
}

std::string clogging_markdown(const std::vector<CloggingRow>& rows) {
  std::string md =
      "Mean avalanche size <s> per (shape, outlet width D), pooled over the seeds, with its standard error and the "
      "number of avalanches it rests on.\n\n"
      "| shape | D (mm) | D/d_eq | seeds | avalanches | <s> | standard error |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const CloggingRow& r : rows)
    md += fmt::format("| {} | {:.3f} | {:.3f} | {} | {} | {} | {} |\n", r.shape, r.orifice * 1e3,
                      r.orifice / r.equivalent_diameter, r.repeats, r.size.avalanches,
                      r.size.avalanches > 0 ? fmt::format("{:.4g}", r.size.mean) : "-",
                      r.size.standard_error ? fmt::format("{:.3g}", *r.size.standard_error) : "-");
  md += "\nFits of <s>(x = D/d_eq) per shape, least squares on ln <s> (rms of the log residual: the smaller, the "
        "closer the form):\n\n"
        "| shape | A exp(B x^2): A | B | rms | C / (x_c - x)^gamma: C | x_c | gamma | rms |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const std::string& shape : shape_names(rows)) {
    const std::vector<SizePoint> pts = size_points(rows, shape);
    const auto e = fit_exponential_square(pts);
    const auto w = fit_power_divergence(pts);
    const auto rms = [&](double r, int parameters) {
      return fmt::format("{:.3g}{}", r, spare_widths(pts, parameters) == 0 ? " (no spare width)" : "");
    };
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", shape, e ? fmt::format("{:.4g}", e->A) : "-",
                      e ? fmt::format("{:.4g}", e->B) : "-",
                      e ? rms(e->rms_log_residual, kExponentialSquareParameters) : "-",
                      w ? fmt::format("{:.4g}", w->C) : "-", w ? fmt::format("{:.4g}", w->x_c) : "-",
                      w ? fmt::format("{:.4g}", w->gamma) : "-",
                      w ? rms(w->rms_log_residual, kPowerDivergenceParameters) : "-");
  }
  md += "\nThe exponential form needs two widths, the power law three; `-` where a shape has fewer. A form "
        "fitted to as many widths as it has parameters has no spare width: it passes through (or as near as its "
        "range allows) every point, and its rms does not test it. Plot: clogging.svg.\n";
  return md;
}

}  // namespace sipdem::study

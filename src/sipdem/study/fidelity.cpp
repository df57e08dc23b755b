#include "sipdem/study/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sipdem/study/study_plan.hpp"

namespace sipdem::study {

namespace {

std::optional<double> number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? std::optional<double>(j[key].get<double>()) : std::nullopt;
}

std::string cell(const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : std::string(); }
std::string shown(const std::optional<double>& v, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("-");
}

const ProbeFigures* probe_of(const ProbeTable& probes, const StudyRow& r) {
  const auto it = probes.find(r.configuration + "/" + r.shape);
  return it == probes.end() ? nullptr : &it->second;
}

// The configurations given, in the order of fidelity_configurations().
std::vector<std::string> in_study_order(const std::vector<std::string>& configurations) {
  std::vector<std::string> out;
  for (const StudyConfiguration& c : fidelity_configurations())
    if (std::find(configurations.begin(), configurations.end(), c.name) != configurations.end()) out.push_back(c.name);
  return out;
}

// The (base angle, orifice) pairs of the rows, in order of first appearance.
std::vector<std::pair<double, double>> settings_of(const std::vector<StudyRow>& rows) {
  std::vector<std::pair<double, double>> out;
  for (const StudyRow& r : rows)
    if (std::find(out.begin(), out.end(), std::pair{r.base_angle, r.orifice}) == out.end())
      out.emplace_back(r.base_angle, r.orifice);
  return out;
}

const StudyRow* find_row(const std::vector<StudyRow>& rows, const std::string& configuration, const std::string& shape,
                         double angle, double orifice) {
  for (const StudyRow& r : rows)
    if (r.configuration == configuration && r.shape == shape && r.base_angle == angle && r.orifice == orifice) return &r;
  return nullptr;
}

bool has_shape(const std::vector<StudyRow>& rows, const std::string& shape) {
  return std::any_of(rows.begin(), rows.end(), [&](const StudyRow& r) { return r.shape == shape; });
}

// The polygons of the study, fewest sides first.
std::vector<std::string> polygons_of(const std::vector<StudyRow>& rows) {
  std::vector<std::string> out;
  for (const StudyShape& s : roundness_shapes())
    if (s.sides > 0 && has_shape(rows, s.name)) out.push_back(s.name);
  return out;
}

// Ranks 1..n, ties sharing their mean rank.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<double> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    double below = 0.0, equal = 0.0;
    for (double x : v) {
      below += x < v[i] ? 1.0 : 0.0;
      equal += x == v[i] ? 1.0 : 0.0;
    }
    out[i] = below + (equal + 1.0) / 2.0;
  }
  return out;
}

// Spearman's rank correlation: Pearson's of the ranks; empty under 3 points or with no
// spread of flow rates.
std::optional<double> rank_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 3) return std::nullopt;
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size()), mean = (n + 1.0) / 2.0;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx == 0.0 || syy == 0.0) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

// The verdict of an effect from its values: the sign of the first value decides.
void judge(ShapeEffect& e, const std::vector<std::string>& configurations) {
  std::optional<bool> positive;
  for (size_t i = 0; i < configurations.size(); ++i) {
    const auto& v = e.values[i];
    if (!v || *v == 0.0) {
      e.missing.push_back(configurations[i]);
      continue;
    }
    if (!positive) positive = *v > 0.0;
    if ((*v > 0.0) != *positive) e.differing.push_back(configurations[i]);
    if (e.spread[i] && std::abs(*v) <= *e.spread[i]) e.within_spread.push_back(configurations[i]);
  }
  e.holds = positive && e.differing.empty() && e.missing.empty();
}

ShapeEffect difference(const std::vector<StudyRow>& rows, const std::vector<std::string>& configurations,
                       const std::string& a, const std::string& b, double angle, double orifice) {
  ShapeEffect e{fmt::format("flow({}) - flow({})", a, b), angle, orifice, {}, {}, false, {}, {}, {}};
  for (const std::string& c : configurations) {
    const StudyRow *ra = find_row(rows, c, a, angle, orifice), *rb = find_row(rows, c, b, angle, orifice);
    const bool both = ra && rb && ra->flow_particles.mean && rb->flow_particles.mean;
    e.values.push_back(both ? std::optional<double>(*ra->flow_particles.mean - *rb->flow_particles.mean)
                            : std::nullopt);
    const bool spread = both && ra->flow_particles.sd && rb->flow_particles.sd;
    e.spread.push_back(spread ? std::optional<double>(2.0 * std::sqrt(std::pow(*ra->flow_particles.sd, 2) /
                                                                           ra->flow_particles.n +
                                                                       std::pow(*rb->flow_particles.sd, 2) /
                                                                           rb->flow_particles.n))
                              : std::nullopt);
  }
  judge(e, configurations);
  return e;
}

ShapeEffect trend(const std::vector<StudyRow>& rows, const std::vector<std::string>& configurations, double angle,
                  double orifice) {
  ShapeEffect e{"rank correlation of flow rate with roundness", angle, orifice, {}, {}, false, {}, {}, {}};
  for (const std::string& c : configurations) {
    std::vector<double> roundness, flow;
    for (const StudyRow& r : rows)
      if (r.configuration == c && r.base_angle == angle && r.orifice == orifice && r.flow_particles.mean) {
        roundness.push_back(r.roundness);
        flow.push_back(*r.flow_particles.mean);
      }
    e.values.push_back(rank_correlation(roundness, flow));
    e.spread.emplace_back();
  }
  judge(e, configurations);
  return e;
}

RoundnessShare share(const std::vector<StudyRow>& rows, const std::vector<std::string>& configurations,
                     const std::string& round, const std::string& angular, double angle, double orifice) {
  RoundnessShare s{round + "/" + angular, angle, orifice, {}, {}, std::nullopt};
  std::vector<std::optional<double>> effect;
  for (const std::string& c : configurations) {
    const StudyRow *ra = find_row(rows, c, round, angle, orifice), *rb = find_row(rows, c, angular, angle, orifice);
    const bool both = ra && rb && ra->flow_particles.mean && rb->flow_particles.mean && *rb->flow_particles.mean > 0.0;
    s.ratios.push_back(both ? std::optional<double>(*ra->flow_particles.mean / *rb->flow_particles.mean)
                            : std::nullopt);
    effect.push_back(both ? std::optional<double>(*s.ratios.back() - 1.0) : std::nullopt);
  }
  std::optional<double> paper;
  if (!configurations.empty() && configurations.front() == "paper" && effect.front() && *effect.front() != 0.0)
    paper = effect.front();
  const auto& all = fidelity_configurations();
  for (size_t i = 0; i + 1 < configurations.size(); ++i) {
    RoundnessShare::Step step{configurations[i], configurations[i + 1], {}, std::nullopt, std::nullopt};
    // What the step removes: every configuration's own removal after `from` up to `to`.
    std::vector<std::string> removes;
    bool after = false;
    for (const StudyConfiguration& c : all) {
      if (after) removes.push_back(c.removes);
      if (c.name == step.from) after = true;
      if (c.name == step.to) break;
    }
    step.removes = fmt::format("{}", fmt::join(removes, "; "));
    if (effect[i] && effect[i + 1]) step.change = *effect[i] - *effect[i + 1];
    if (step.change && paper) step.share = *step.change / *paper;
    s.steps.push_back(std::move(step));
  }
  if (paper && effect.back()) s.remaining = *effect.back() / *paper;
  return s;
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

nlohmann::json optional_list(const std::vector<std::optional<double>>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& x : v) a.push_back(optional_json(x));
  return a;
}

}  // namespace

ProbeFigures probe_figures(const nlohmann::json& probe) {
  ProbeFigures f;
  if (!probe.is_object()) return f;
  f.face_restitution = number(probe, "face_restitution");
  f.corner_restitution = number(probe, "corner_restitution");
  f.face_on_face_onset_deg = number(probe, "face_on_face_onset_deg");
  if (probe.contains("onset_mode") && probe["onset_mode"].is_string()) f.onset_mode = probe["onset_mode"];
  const auto envelope = number(probe, "envelope_area");
  const auto area = probe.contains("settings") ? number(probe["settings"], "area") : std::nullopt;
  if (envelope && area && *area > 0.0) f.envelope_area_over_a = *envelope / *area;
  return f;
}

std::string fidelity_summary_csv(const std::vector<StudyRow>& rows, const ProbeTable& probes) {
  std::string out = "configuration," + summary_csv_header() +
                    ",face_restitution,corner_restitution,face_on_face_onset_deg,onset_mode,envelope_area_over_A\n";
  for (const StudyRow& r : rows) {
    const ProbeFigures* p = probe_of(probes, r);
    out += fmt::format("{},{},", r.configuration, summary_csv_cells(r));
    out += p ? fmt::format("{},{},{},{},{}\n", cell(p->face_restitution), cell(p->corner_restitution),
                           cell(p->face_on_face_onset_deg), p->onset_mode, cell(p->envelope_area_over_a))
             : std::string(",,,,\n");
  }
  return out;
}

std::string fidelity_summary_markdown(const std::vector<StudyRow>& rows, const ProbeTable& probes,
                                      const std::vector<std::string>& configurations) {
  std::string out;
  for (const std::string& name : configurations) {
    const auto c = find_configuration(name);
    std::vector<StudyRow> mine;
    for (const StudyRow& r : rows)
      if (r.configuration == name) mine.push_back(r);
    out += fmt::format("## {}\n\nKeys: {}. Removes {}.\n\n", name, fmt::join(c->sets, ", "), c->removes);
    out += mine.empty() ? std::string("No case finished.\n") : summary_markdown(mine);
    out += "\nProbe (`sipdem probe`):\n\n| shape | face restitution | corner restitution | face-on-face onset (deg) |"
           " onset mode | envelope area / A |\n| --- | --- | --- | --- | --- | --- |\n";
    std::vector<std::string> shapes;
    for (const StudyRow& r : mine)
      if (std::find(shapes.begin(), shapes.end(), r.shape) == shapes.end()) shapes.push_back(r.shape);
    for (const std::string& shape : shapes) {
      const auto it = probes.find(name + "/" + shape);
      if (it == probes.end()) {
        out += fmt::format("| {} | - | - | - | - | - |\n", shape);
        continue;
      }
      const ProbeFigures& p = it->second;
      out += fmt::format("| {} | {} | {} | {} | {} | {} |\n", shape, shown(p.face_restitution, "{:.3f}"),
                         shown(p.corner_restitution, "{:.3f}"), shown(p.face_on_face_onset_deg, "{:.1f}"),
                         p.onset_mode.empty() ? "-" : p.onset_mode, shown(p.envelope_area_over_a, "{:.3f}"));
    }
    out += "\n";
  }
  return out;
}

FidelityFindings fidelity_findings(const std::vector<StudyRow>& rows, const std::vector<std::string>& configurations) {
  FidelityFindings f;
  f.configurations = in_study_order(configurations);
  // The circle against the most-sided and the least-round polygon, and the two least
  // round against each other: circle/decagon, circle/triangle, square/triangle in the
  // full series.
  const std::vector<std::string> polygons = polygons_of(rows);
  std::vector<std::string> against;  // the circle's partners
  if (has_shape(rows, "circle") && !polygons.empty()) {
    against.push_back(polygons.back());
    if (polygons.size() > 1) against.push_back(polygons.front());
  }
  for (const auto& [angle, orifice] : settings_of(rows)) {
    f.effects.push_back(trend(rows, f.configurations, angle, orifice));
    for (const std::string& polygon : against)
      f.effects.push_back(difference(rows, f.configurations, "circle", polygon, angle, orifice));
    if (polygons.size() > 1)
      f.effects.push_back(difference(rows, f.configurations, polygons[1], polygons[0], angle, orifice));
    for (auto it = against.rbegin(); it != against.rend(); ++it)
      f.shares.push_back(share(rows, f.configurations, "circle", *it, angle, orifice));
  }
  return f;
}

nlohmann::json to_json(const FidelityFindings& f) {
  nlohmann::json effects = nlohmann::json::array(), shares = nlohmann::json::array();
  for (const ShapeEffect& e : f.effects)
    effects.push_back({{"effect", e.effect},
                       {"base_angle", e.base_angle},
                       {"orifice", e.orifice},
                       {"values", optional_list(e.values)},
                       {"spread", optional_list(e.spread)},
                       {"holds_in_every_configuration", e.holds},
                       {"differing", e.differing},
                       {"missing", e.missing},
                       {"within_spread", e.within_spread}});
  for (const RoundnessShare& s : f.shares) {
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& st : s.steps)
      steps.push_back({{"from", st.from},
                       {"to", st.to},
                       {"removes", st.removes},
                       {"change", optional_json(st.change)},
                       {"share_of_paper_effect", optional_json(st.share)}});
    shares.push_back({{"ratio", s.ratio},
                      {"base_angle", s.base_angle},
                      {"orifice", s.orifice},
                      {"ratios", optional_list(s.ratios)},
                      {"steps", steps},
                      {"remaining_share", optional_json(s.remaining)}});
  }
  nlohmann::json configurations = nlohmann::json::array();
  for (const std::string& name : f.configurations) {
    const auto c = find_configuration(name);
    configurations.push_back({{"name", name}, {"keys", c->sets}, {"removes", c->removes}});
  }
  return {{"configurations", configurations}, {"effects", effects}, {"shares", shares}};
}

}  // namespace sipdem::study

#pragma once
// The fidelity study's tables and findings: the roundness rows of every configuration with
// the probe's figures of their (configuration, shape), the shape effects that hold in
// every configuration, and how much of the paper model's roundness effect each step
// from one configuration to the next removes.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sipdem/study/study_results.hpp"

namespace sipdem::study {

// What `sipdem probe` measured for one (configuration, shape).
struct ProbeFigures {
  std::optional<double> face_restitution, corner_restitution, face_on_face_onset_deg;
  std::string onset_mode;                      // "slide", "tip", "roll" or "none"
  std::optional<double> envelope_area_over_a;  // envelope area / A
};
// From the probe's JSON object; fields it lacks stay empty.
ProbeFigures probe_figures(const nlohmann::json& probe);

// Probe figures keyed by "<configuration>/<shape>", as StudyProbe::name.
using ProbeTable = std::map<std::string, ProbeFigures>;

// summary.csv of the fidelity study: the configuration, the roundness study's columns,
// and the probe's figures of the row's (configuration, shape) (empty where none finished).
std::string fidelity_summary_csv(const std::vector<StudyRow>& rows, const ProbeTable& probes);
// summary.md: per configuration its roundness table, and the probe figures per shape.
std::string fidelity_summary_markdown(const std::vector<StudyRow>& rows, const ProbeTable& probes,
                                      const std::vector<std::string>& configurations);

// One shape effect at one (base angle, orifice), measured in every configuration: a
// flow-rate difference between two shapes (particles/s: the circle against the most-sided
// and the least-round polygon, the two least-round against each other), or the rank correlation of
// flow rate with roundness. It holds in every configuration when each has a value of
// the same sign as the first.
struct ShapeEffect {
  std::string effect;  // "flow(circle) - flow(decagon)", "rank correlation of flow rate with roundness"
  double base_angle = 0.0, orifice = 0.0;
  std::vector<std::optional<double>> values;  // per configuration, in the order given
  std::vector<std::optional<double>> spread;  // two standard errors of a difference, from 2 seeds up
  bool holds = false;
  std::vector<std::string> differing, missing;  // configurations of the other sign, without a value
  std::vector<std::string> within_spread;      // configurations whose |value| is within its spread
};

// A roundness ratio (flow(circle) / flow(triangle) and / flow(decagon): the least-round and
// the most-sided polygon of the study) per configuration,
// its effect E = ratio - 1, and each step between consecutive configurations (in the
// order of fidelity_configurations()): the change E(from) - E(to) and its share of
// E(paper). `remaining` is E of the last configuration over E(paper).
struct RoundnessShare {
  std::string ratio;  // "circle/triangle"
  double base_angle = 0.0, orifice = 0.0;
  std::vector<std::optional<double>> ratios;  // per configuration
  struct Step {
    std::string from, to, removes;
    std::optional<double> change, share;
  };
  std::vector<Step> steps;
  std::optional<double> remaining;
};

struct FidelityFindings {
  std::vector<std::string> configurations;  // in the order of fidelity_configurations()
  std::vector<ShapeEffect> effects;
  std::vector<RoundnessShare> shares;
};

// From the aggregated rows of the configurations given (any order).
FidelityFindings fidelity_findings(const std::vector<StudyRow>& rows, const std::vector<std::string>& configurations);
nlohmann::json to_json(const FidelityFindings& f);

}  // namespace sipdem::study

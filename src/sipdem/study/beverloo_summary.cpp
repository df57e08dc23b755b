#include "sipdem/study/beverloo_summary.hpp"

#include "sipdem/study/beverloo.hpp"

namespace sipdem::study {

namespace {

nlohmann::json fit_json(const std::optional<BeverlooFit>& f) {
  if (!f) return nullptr;
  return {{"C", f->C}, {"k", f->k}, {"n", f->n}, {"rms_relative_error", f->rms_relative_error}};
}

}  // namespace

nlohmann::json beverloo_summary(const std::vector<StudyRow>& rows) {
  nlohmann::json groups = nlohmann::json::array();
  std::vector<bool> used(rows.size(), false);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (used[i]) continue;
    const StudyRow& first = rows[i];
    std::vector<BeverlooPoint> points;
    nlohmann::json pts = nlohmann::json::array();
    for (size_t j = i; j < rows.size(); ++j) {
      const StudyRow& r = rows[j];
      if (r.shape != first.shape || r.base_angle != first.base_angle) continue;
      used[j] = true;
      if (!r.flow_kg.mean || !r.voidage_at_opening.mean) continue;
      const BeverlooPoint p{r.orifice, *r.flow_kg.mean, (1.0 - *r.voidage_at_opening.mean) * r.density};
      points.push_back(p);
      pts.push_back({{"orifice", p.orifice},
                     {"flow_kg_per_second_per_metre", p.flow},
                     {"flow_sd", r.flow_kg.sd ? nlohmann::json(*r.flow_kg.sd) : nlohmann::json()},
                     {"bulk_density", p.bulk_density},
                     {"C_at_reference_k", beverloo_c(p, first.equivalent_diameter, reference_k)}});
    }
    groups.push_back({{"shape", first.shape},
                      {"sides", first.sides},
                      {"base_angle", first.base_angle},
                      {"d", first.equivalent_diameter},
                      {"density", first.density},
                      {"points", pts},
                      {"fit", fit_json(fit_beverloo(points, first.equivalent_diameter))},
                      {"free_exponent_fit", fit_json(fit_beverloo_free_exponent(points, first.equivalent_diameter))}});
  }
  return {{"law", "W = C rho_b sqrt(g) (D - k d)^n, rho_b = (1 - voidage_at_opening) rho, d = d_eq"},
          {"g", standard_gravity},
          {"reference_k", reference_k},
          {"literature_C_range", {0.5, 1.1}},
          {"groups", groups}};
}

}  // namespace sipdem::study

#pragma once
// beverloo.json of a study: for each (shape, base angle), the measured flow rate at each
// orifice width with the Beverloo C it implies at the literature's k = 1.5, and, where the
// study spans enough widths, the fits of C and k (n = 3/2) and of C, k and n.
#include <vector>

#include <nlohmann/json.hpp>

#include "sipdem/study/study_results.hpp"

namespace sipdem::study {

inline constexpr double reference_k = 1.5;  // middle of the literature's k = 1-2 (docs/validation.md)

nlohmann::json beverloo_summary(const std::vector<StudyRow>& rows);

}  // namespace sipdem::study

#pragma once
// outlet_profile.csv and outlet_profile.svg of a hopper run: the time-averaged profiles
// across the orifice and the fitted self-similar form (measure/outlet_profile.hpp).
#include <optional>
#include <string>
#include <vector>

#include "sipdem/measure/outlet_profile.hpp"

namespace sipdem {

inline constexpr const char* outlet_profile_header = "x_over_D,v_y,solid_fraction,samples,fit_v_y";

// The whole file, header included: one row per bin, v_y empty where no solid passed,
// fit_v_y = -v0 sqrt(1 - (2x/D)^2) (empty without a fit).
std::string outlet_profile_csv(const std::vector<OutletBin>& profile, const std::optional<SelfSimilarFit>& fit);

// The plot: -v_y against 2x/D (points) with the fitted form (line), and the solid
// fraction (dashed, right axis, 0 to 1); `title` heads it.
std::string outlet_profile_svg(const std::vector<OutletBin>& profile, const std::optional<SelfSimilarFit>& fit,
                               const std::string& title);

}  // namespace sipdem

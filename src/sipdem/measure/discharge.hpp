#pragma once
// The discharge curve (exit time of every discharged particle) and the flow rate as the
// slope of a least-squares line through the steady part of it.
#include <cstdint>
#include <optional>
#include <vector>

namespace sipdem {

// The steady discharge (fraction of the charge discharged) over which the flow rate is
// fitted, and the mean fields and the outlet profile are averaged without refill.
inline constexpr double steady_fraction_lo = 0.2, steady_fraction_hi = 0.8;

struct FlowRateFit {
  double particles_per_second = 0.0;
  double intercept = 0.0;   // particles at t = 0 of the fit line
  int points = 0;           // exits inside the fitted window
};

// exit_times: ascending times (s since opening) of the discharged particles; total: the
// particles in the bed at opening. Fits count(t) on the exits with fraction in [lo, hi].
// Empty if fewer than 3 exits fall in the window.
std::optional<FlowRateFit> fit_flow_rate(const std::vector<double>& exit_times, int total,
                                         double lo = steady_fraction_lo, double hi = steady_fraction_hi);

// The flow rate of each species of a mixture: the least-squares slope of the species' own
// cumulative exits against time over the exits that fit_flow_rate fits, so that the
// species' rates sum to the total's (the slope is linear in the counts). `species` holds
// the species (0 .. n-1) of each exit. Empty where fit_flow_rate is.
std::vector<double> species_flow_rates(const std::vector<double>& exit_times, const std::vector<int32_t>& species,
                                       size_t n, int total, double lo = 0.2, double hi = 0.8);

// Time (s since opening) at which the discharged fraction first reaches f; empty if never.
std::optional<double> time_to_fraction(const std::vector<double>& exit_times, int total, double f);

}  // namespace sipdem

#pragma once
// The two forms of the mean avalanche size <s> against the outlet width x = D/d of a 2D silo:
//   exponential in x^2 (Janda et al. 2008, EPL 84, 44002):   <s> = A exp(B x^2)
//   power-law divergence (Zuriguel et al. 2005, PRE 71, 051303): <s> = C / (x_c - x)^gamma
// both fitted by least squares on log <s>, so that a user can compare their residuals.
#include <optional>
#include <vector>

namespace sipdem::study {

struct SizePoint {
  double x = 0.0;     // D / d_eq
  double mean = 0.0;  // <s>, particles, > 0
};

struct ExponentialSquareFit {
  double A = 0.0, B = 0.0;
  double rms_log_residual = 0.0;  // sqrt(mean (ln <s> - ln fit)^2)
};

struct PowerDivergenceFit {
  double C = 0.0, x_c = 0.0, gamma = 0.0;
  double rms_log_residual = 0.0;
};

// The parameters of each form. A fit to as many distinct widths has no spare width: it
// passes through (or as near as its range allows) every point, and its residual tests
// nothing.
inline constexpr int kExponentialSquareParameters = 2, kPowerDivergenceParameters = 3;
// Distinct widths beyond a form's parameters: the degrees of freedom of its residual.
int spare_widths(const std::vector<SizePoint>& points, int parameters);

double exponential_square_size(const ExponentialSquareFit& f, double x);
double power_divergence_size(const PowerDivergenceFit& f, double x);  // infinite at and above x_c

// ln <s> = ln A + B x^2 is linear in x^2. Needs two distinct widths; empty otherwise.
std::optional<ExponentialSquareFit> fit_exponential_square(const std::vector<SizePoint>& points);

// For each x_c on a grid above the widest x (up to x_max + max_gap), ln <s> = ln C - gamma
// ln(x_c - x) is linear; the x_c of least squared log residual wins, refined by nested grids.
// Needs three distinct widths; empty otherwise.
std::optional<PowerDivergenceFit> fit_power_divergence(const std::vector<SizePoint>& points, double max_gap = 20.0);

}  // namespace sipdem::study

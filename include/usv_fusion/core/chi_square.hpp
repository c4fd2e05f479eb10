#pragma once
// Chi-square quantiles for the innovation gate (docs/design.md, Reliability rules).
// Computed once at configuration time, never in the hot path.
#include <cmath>
#include <limits>

namespace usv_fusion {

/// Regularised lower incomplete gamma P(a, x) (series for x < a + 1, else continued fraction).
inline double regularized_gamma_p(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 500; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return sum * std::exp(log_prefix);
  }
  // Lentz's continued fraction for Q(a, x).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

/// Chi-square CDF with k degrees of freedom.
inline double chi_square_cdf(double x, int k) { return regularized_gamma_p(0.5 * k, 0.5 * x); }

/// Chi-square quantile: the x with CDF(x; k) = p, for 0 < p < 1 (bisection to 1e-12 relative).
inline double chi_square_quantile(double p, int k) {
  if (!(p > 0.0 && p < 1.0) || k < 1) return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = 1.0;
  while (chi_square_cdf(hi, k) < p) hi *= 2.0;
  for (int i = 0; i < 200 && (hi - lo) > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, k) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace usv_fusion

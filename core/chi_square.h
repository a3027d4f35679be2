#pragma once
// Chi-square distribution: its CDF through the regularized lower incomplete gamma function,
// and its quantiles by inverting that CDF numerically, for the NEES consistency bounds.

namespace mimic::core {

// P(a, x) = γ(a, x) / Γ(a), a > 0, x >= 0 (series for x < a + 1, continued fraction beyond).
double RegularizedLowerGamma(double a, double x);

// The CDF of chi-square with `dof` degrees of freedom (dof > 0) at x.
double ChiSquareCdf(double x, double dof);

// The x with ChiSquareCdf(x, dof) = probability, 0 < probability < 1; relative accuracy ~1e-12.
double ChiSquareQuantile(double probability, double dof);

// The two-sided interval holding `confidence` of the mass (e.g. 0.95: the 2.5% and 97.5%
// quantiles; for 3 dof 0.2158 and 9.3484).
struct ChiSquareInterval {
  double dof = 0.0;
  double confidence = 0.0;
  double lower = 0.0;
  double upper = 0.0;
};
ChiSquareInterval TwoSidedChiSquareInterval(double dof, double confidence);

}  // namespace mimic::core

#include "core/chi_square.h"

#include <cmath>

#include "core/error.h"

namespace mimic::core {

namespace {

constexpr int kMaxSeriesTerms = 1000;
constexpr double kSeriesTolerance = 1e-16;
// Lentz's method: a tiny number standing in for zero denominators.
constexpr double kLentzTiny = 1e-300;
constexpr int kBisectionIterations = 200;
constexpr double kQuantileRelativeTolerance = 1e-13;

// Series: P(a,x) = e^{-x} x^a / Γ(a+1) · Σ_n x^n / ((a+1)···(a+n)).
double LowerGammaSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxSeriesTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kSeriesTolerance) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for Q(a,x) = 1 - P(a,x) (modified Lentz), good for x >= a + 1.
double UpperGammaContinuedFraction(double a, double x) {
  double b = x + 1.0 - a;
  double c = 1.0 / kLentzTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxSeriesTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kLentzTiny) d = kLentzTiny;
    c = b + an / c;
    if (std::abs(c) < kLentzTiny) c = kLentzTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kSeriesTolerance) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double RegularizedLowerGamma(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) {
    throw core::Error("regularized gamma: needs a > 0 and x >= 0, got a = " + std::to_string(a) +
                      ", x = " + std::to_string(x));
  }
  if (x == 0.0) return 0.0;
  if (x < a + 1.0) return LowerGammaSeries(a, x);
  return 1.0 - UpperGammaContinuedFraction(a, x);
}

double ChiSquareCdf(double x, double dof) {
  if (x <= 0.0) return 0.0;
  return RegularizedLowerGamma(0.5 * dof, 0.5 * x);
}

double ChiSquareQuantile(double probability, double dof) {
  if (!(probability > 0.0 && probability < 1.0) || !(dof > 0.0)) {
    throw core::Error("chi-square quantile: needs 0 < p < 1 and dof > 0, got p = " +
                      std::to_string(probability) + ", dof = " + std::to_string(dof));
  }
  // Bracket: the CDF is increasing; grow the upper end until it holds the probability.
  double lo = 0.0;
  double hi = dof + 1.0;
  while (ChiSquareCdf(hi, dof) < probability) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < kBisectionIterations && hi - lo > kQuantileRelativeTolerance * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (ChiSquareCdf(mid, dof) < probability) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

ChiSquareInterval TwoSidedChiSquareInterval(double dof, double confidence) {
  ChiSquareInterval interval;
  interval.dof = dof;
  interval.confidence = confidence;
  const double tail = 0.5 * (1.0 - confidence);
  interval.lower = ChiSquareQuantile(tail, dof);
  interval.upper = ChiSquareQuantile(1.0 - tail, dof);
  return interval;
}

}  // namespace mimic::core

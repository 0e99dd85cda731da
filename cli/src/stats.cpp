#include "cli/stats.hpp"

#include <cmath>
#include <stdexcept>

namespace adit {
namespace {

// Continued fraction of the incomplete beta (Lentz's method).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return h;
}

// x with I_x(a, b) = p, by bisection (I is increasing in x).
double inverseBeta(double p, double a, double b) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (incompleteBeta(a, b, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double incompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double lbeta = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  const double front = std::exp(lbeta + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * betaContinuedFraction(a, b, x) / a;
  return 1.0 - front * betaContinuedFraction(b, a, 1.0 - x) / b;
}

Interval clopperPearson(int k, int n, double alpha) {
  if (n <= 0 || k < 0 || k > n) throw std::invalid_argument("clopperPearson: need 0 <= k <= n, n > 0");
  Interval r;
  r.lo = k == 0 ? 0.0 : inverseBeta(alpha / 2.0, k, n - k + 1.0);
  r.hi = k == n ? 1.0 : inverseBeta(1.0 - alpha / 2.0, k + 1.0, n - k);
  return r;
}

double Sprt::llr(int k, int n) const { return k * std::log(p1 / p0) + (n - k) * std::log((1.0 - p1) / (1.0 - p0)); }

std::string Sprt::decide(int k, int n) const {
  const double upper = std::log((1.0 - beta) / alpha), lower = std::log(beta / (1.0 - alpha));
  const double l = llr(k, n);
  if (l >= upper) return "accept H1";
  if (l <= lower) return "accept H0";
  return "continue";
}

}  // namespace adit

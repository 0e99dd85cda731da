#pragma once
// Statistics of a sweep: binomial intervals and the sequential probability ratio test.
#include <string>

namespace adit {

// Regularized incomplete beta function I_x(a, b).
double incompleteBeta(double a, double b, double x);

struct Interval {
  double lo, hi;
};
// Exact (Clopper-Pearson) two-sided interval for k successes in n trials, confidence 1 - alpha.
Interval clopperPearson(int k, int n, double alpha = 0.05);

// Wald's SPRT for a rate: H0 p <= p0 against H1 p >= p1, errors alpha and beta.
struct Sprt {
  double p0 = 0.01, p1 = 0.05, alpha = 0.05, beta = 0.05;
  // "accept H0" (rate at most p0), "accept H1" (at least p1) or "continue".
  std::string decide(int k, int n) const;
  double llr(int k, int n) const;  // log likelihood ratio of H1 over H0
};

}  // namespace adit

#include "app/student_t.h"

#include <cmath>

#include "core/check.h"

namespace tocsim::app {
namespace {

// the continued fraction of the regularized incomplete beta function I_x(a, b) (modified Lentz)
double BetaFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 1000; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    for (int step = 0; step < 2; ++step) {
      d = 1.0 + num * d;
      if (std::fabs(d) < kTiny) d = kTiny;
      c = 1.0 + num / c;
      if (std::fabs(c) < kTiny) c = kTiny;
      d = 1.0 / d;
      const double delta = d * c;
      h *= delta;
      if (step == 1 && std::fabs(delta - 1.0) < kEps) return h;
      num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    }
  }
  return h;
}

double IncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaFraction(a, b, x) / a;
  return 1.0 - front * BetaFraction(b, a, 1.0 - x) / b;
}

// P(T <= t) for t >= 0
double StudentCdf(double t, int dof) {
  const double v = dof;
  return 1.0 - 0.5 * IncompleteBeta(v / 2.0, 0.5, v / (v + t * t));
}

}  // namespace

double StudentTQuantile(double level, int dof) {
  TOCSIM_CHECK(dof >= 1 && level > 0.0 && level < 1.0);
  const double p = 1.0 - (1.0 - level) / 2.0;
  // bisection: the CDF is monotonic, and t below 1e7 covers dof 1 at level 1 - 1e-7
  double lo = 0.0, hi = 1e7;
  for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (StudentCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MeanCi MeanWithCi(const std::vector<double>& values, double level) {
  TOCSIM_CHECK(!values.empty());
  MeanCi r;
  r.n = static_cast<int>(values.size());
  double sum = 0.0;
  for (const double v : values) sum += v;
  r.mean = sum / r.n;
  if (r.n < 2) return r;
  double ss = 0.0;
  for (const double v : values) ss += (v - r.mean) * (v - r.mean);
  const double sd = std::sqrt(ss / (r.n - 1));
  r.half_width = StudentTQuantile(level, r.n - 1) * sd / std::sqrt(static_cast<double>(r.n));
  return r;
}

}  // namespace tocsim::app

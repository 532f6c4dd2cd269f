#pragma once
/// \file Means and Student-t confidence intervals over a run's seeds (sweep.md, results.md).

#include <optional>
#include <vector>

namespace tocsim::app {

/// The two-sided quantile t_{1 - (1 - level) / 2, dof} of Student's t distribution, such as
/// 12.706 for level 0.95 and dof 1. Precondition: dof >= 1, 0 < level < 1.
double StudentTQuantile(double level, int dof);

/// Mean and confidence interval half-width of a sample.
struct MeanCi {
  double mean = 0.0;
  std::optional<double> half_width;  ///< none for fewer than two values
  int n = 0;
};

/// Mean of `values` and the Student-t interval at `level` (0.95: 95 %). Precondition: not empty.
MeanCi MeanWithCi(const std::vector<double>& values, double level = 0.95);

}  // namespace tocsim::app

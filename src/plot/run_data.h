#pragma once
/// \file Private to src/plot: one run folder's trace and summary, split by robot for plotting.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostic.h"

namespace tocsim::plot {

/// One robot's logged samples, in trace order (SI units: rad/s, rad/s^2, N m, m/s, m).
struct RobotSeries {
  std::vector<double> t_s, wR, wL, aR, aL, tauR, tauL, slipR, slipL;
  std::vector<double> x, y;    ///< position (m)
  std::vector<double> sx, sy;  ///< formation runs: the slot's position (m); empty otherwise
};

/// summary.json's `formation` object (ALGORITHM.md section 9).
struct FormationSummary {
  double tol_m = 0;                   ///< settle band on F(t)
  std::optional<double> settle_time;  ///< t_f (s); none when F never stays in the band
  std::string shape;
};

/// A run folder read for plotting; read-only once loaded.
struct RunData {
  std::filesystem::path dir;
  std::string world, law, engine;
  int n_robots = 0;
  double tau_max_Nm = 0;
  double E0 = 0;                             ///< rad/s, from summary.json
  double tol = 0;                            ///< convergence band as a fraction of E0
  double lower_bound_s = 0;                  ///< T*
  std::optional<double> convergence_time_s;  ///< t_c; none when not converged
  std::array<double, 2> q_r{};  ///< reference wheel speeds (right, left) at t = 0, rad/s
  /// the piecewise-constant schedule (t, wR, wL), first at t = 0; q_r alone when absent
  std::vector<std::array<double, 3>> schedule;
  /// q_r in force at time t
  std::array<double, 2> ReferenceAt(double t_s) const;
  /// each robot's r_i / r when the wheels differ (summary.json's wheel_radius_scale), else empty:
  /// E compares its wheel speeds times it with q_r (README, "Heterogeneous teams")
  std::vector<double> speed_scale;
  bool has_slip = false;
  std::vector<RobotSeries> robots;  ///< indexed by robot
  /// E(t) = max_i max(|wR_i - q_rR|, |wL_i - q_rL|) at each logged time (ALGORITHM.md section 5);
  /// in a formation run against each robot's own reference wR_ref, wL_ref (section 9).
  std::vector<double> error_t_s, error;
  /// Formation runs (a `formation` object in the summary, slot columns in the trace).
  std::optional<FormationSummary> formation;
  /// F(t) = max_i ||p_i - s_i|| (m) at each logged time (error_t_s); formation runs only.
  std::vector<double> formation_error;
};

/// Reads `dir/trace.csv` and `dir/summary.json`. Bad input naming file and line on a malformed
/// trace (robot ids outside 0..n_robots-1, a tick missing some robot) or a summary lacking a field.
core::Result<RunData> LoadRun(const std::filesystem::path& dir);

/// Drops the samples after t_max_s (keeping at least two per series) so plots show the manoeuvre.
void TrimToTime(RunData* run, double t_max_s);

}  // namespace tocsim::plot

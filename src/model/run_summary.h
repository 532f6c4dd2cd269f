#pragma once
/// \file What a run measured (ALGORITHM.md section 5); written to summary.json by io.

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "model/rigid_report.h"

namespace tocsim::model {

struct SteadyState {
  double from_t_s = 0.0;           ///< start of the window (t_c, or the last second)
  double speed_error_max_rel = 0;  ///< max over window of E(t) / E0
  double speed_error_rms_rel = 0;  ///< RMS over window of E(t) / E0
  double accel_error_max_rel = 0;  ///< max |qdot_i - qdot_r| / (initial accel scale)
  double accel_error_rms_rel = 0;
  double torque_saturated_fraction = 0;  ///< share of window ticks with some |tau| = tau_max
};

/// Wall time (s) the tick loop spent in each of its phases, summed over the run (sim::Simulate).
/// Timing only: it differs from run to run, so it never reaches trace.csv or summary.json.
struct PhaseProfile {
  double sense_s = 0;    ///< engine.Sample and the speed noise
  double control_s = 0;  ///< the controller's Compute and message delivery
  double clamp_s = 0;    ///< the finite check, the clamp to +-tau_max, saturation and chatter
  double measure_s = 0;  ///< E, accelerations, slip, overshoot and crossings
  double log_s = 0;      ///< the observers (trace, video, progress)
  double engine_s = 0;   ///< actuate and step: the torque disturbance and engine.Step
};

/// One row of a profile: a phase's name, as profile.json and `tocsim run --profile` spell it, and
/// its wall time (s).
struct PhaseTime {
  const char* name;
  double seconds;
};

/// The profile's rows in loop order, then "other": what the loop's wall time `wall_time_s` spent
/// outside the phases (progress, the loop itself, the summary), never below 0.
inline std::array<PhaseTime, 7> ProfileRows(const PhaseProfile& p, double wall_time_s) {
  const double phases = p.sense_s + p.control_s + p.clamp_s + p.measure_s + p.log_s + p.engine_s;
  return {{{"sense", p.sense_s},
           {"control", p.control_s},
           {"clamp", p.clamp_s},
           {"measure", p.measure_s},
           {"log", p.log_s},
           {"engine", p.engine_s},
           {"other", std::max(0.0, wall_time_s - phases)}}};
}

/// What a formation run measured on the true poses (ALGORITHM.md section 9).
struct FormationReport {
  std::optional<double> settle_time_s;        ///< t_f: F <= tol from here on; empty when never
  double final_error_m = 0;                   ///< F at the last tick
  double rms_error_last_s_m = 0;              ///< RMS of F over the last second
  double max_error_m = 0;                     ///< largest F
  double heading_error_max_rad = 0;           ///< largest |wrap(yaw_i - yaw_i*)|
  double tol_m = 0;                           ///< the settle band
  double bandwidth_radps = 0;                 ///< the tracker's w_n as resolved
  double v_bound_mps = 0, w_bound_radps = 0;  ///< the correction bounds as resolved
};

struct RunSummary {
  std::string world, engine, law;
  int n_robots = 0;
  double dt_s = 0, duration_s = 0, tau_max_Nm = 0;
  double m = 0, J = 0, r = 0, b = 0, c1 = 0, c2 = 0, Iw = 0;
  bool wheel_inertia = false;
  double gain = 1.0;
  double alpha_max = 0;  ///< +inf for the raw law
  double E0 = 0;         ///< rad/s
  std::optional<double> convergence_time_s;
  /// the first tick at which E <= 1e-9 E0 (0 when E0 = 0): landed, not merely inside the tol band
  std::optional<double> landing_time_s;
  double lower_bound_s = 0;
  std::optional<double> optimality_ratio;
  std::optional<double> saturated_fraction;
  double max_abs_torque_Nm = 0;
  double final_error = 0;  ///< rad/s
  /// largest excursion of a wheel-speed error past zero, against its initial sign, over E0
  /// (0 for a monotone approach; measures the oscillation of paper Fig. 11c)
  double overshoot_rel = 0;
  /// most times one wheel's error swung from one side of the tol band to the other (0 or 1 for a
  /// settling approach, more when it oscillates)
  int max_crossings = 0;
  /// d_max: the most hops from a pinned robot to any robot (ALGORITHM.md section 8)
  int max_hops = 0;
  /// T_d = max_i (d_i dt + T*_i): no law whose information moves one hop per tick lands sooner in
  /// the worst case (ALGORITHM.md section 8; at most T* + d_max dt)
  double relay_bound_s = 0;
  /// ticks after t_c (or in the last second when the run never settles) on which some wheel's
  /// torque changes sign with |tau| >= tau_max / 2 on both sides: chatter
  std::int64_t reversals = 0;
  std::int64_t ticks = 0;
  SteadyState steady;
  bool has_noise = false;
  // rigid-body engine only
  bool has_slip = false;
  double slip_max_mps = 0, slip_rms_mps = 0;
  std::optional<RigidReport> rigid;  ///< anomaly, energy, support, contacts
  /// Why the run stopped before its duration, on any engine: the rigid report's anomaly, an
  /// ideal-model state that became NaN, or a controller failure (README: what a run leaves behind)
  std::optional<Anomaly> stop;
  /// With a formation: F(t) and its settle time; then E and t_c are against each robot's own
  /// reference q_i*, and T* (lower_bound, relay_bound, optimality_ratio) does not apply (null).
  std::optional<FormationReport> formation;
  /// Every warning of the run, the engine's (the rigid report's) first, then the loop's (slip):
  /// summary.json lists them and every front end prints them (sim::RunWarnings).
  std::vector<Warning> warnings;
  double wall_time_s = 0;  ///< the whole loop (timing, not in summary.json)
  PhaseProfile profile;    ///< the loop's wall time by phase (timing, not in summary.json)
};

}  // namespace tocsim::model

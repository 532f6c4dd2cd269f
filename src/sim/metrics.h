#pragma once
/// \file Per-tick records and what they add up to (ALGORITHM.md section 5).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "model/run_summary.h"
#include "model/tick_view.h"

namespace tocsim::sim {

/// E at or below this share of E0 counts as landed (summary.landing_time).
inline constexpr double kLandedFraction = 1e-9;

/// Collects E(t), saturation and acceleration error on every tick, whatever the logging.
class Metrics {
 public:
  Metrics(double dt_s, double tau_max_Nm, double tol)
      : dt_(dt_s), tau_max_(tau_max_Nm), tol_(tol) {}

  /// Records tick k: E on the true speeds (rad/s), whether some motor sits at tau_max, the largest
  /// wheel-acceleration error |qdot_i - qdot_r| (rad/s^2; ignored at k = 0), the largest slip.
  void Record(double error, bool saturated, double accel_error, double slip_max,
              double slip_sq_mean);

  /// Records whether some wheel's torque reversed (chatter) between the previous tick and this one;
  /// call once per tick, alongside Record.
  void RecordReversal(bool reversed) { reversed_.push_back(reversed ? 1 : 0); }

  /// Records tick k's wheel-speed errors e_i = q_i - q_i* (q_r for every robot without a formation)
  /// on the true speeds (rad/s), E being the largest |e_i| (call once per tick, in order): the
  /// overshoot (how far a component has crossed zero against its sign at tick 0) and the crossings
  /// (swings from one side of the tol E0 band to the other, per wheel).
  void RecordWheelErrors(const std::vector<model::RobotSample>& state,
                         std::span<const Eigen::Vector2d> q_ref, double E);
  // (q_ref may hold one entry for the whole team)

  /// RecordWheelErrors in pieces, for a loop that measures the robots in blocks on several
  /// threads: BeginWheelErrors once per tick (serial), WheelErrorsOf for each block of robots
  /// [begin, end) (blocks may run at once: each touches only its robots' state), then
  /// AddWheelErrors with every block's result (serial; maxima, so their order does not matter).
  struct WheelErrors {
    double overshoot = 0.0;
    int max_crossings = 0;
  };
  void BeginWheelErrors(const std::vector<model::RobotSample>& state,
                        std::span<const Eigen::Vector2d> q_ref, double E);
  WheelErrors WheelErrorsOf(const std::vector<model::RobotSample>& state,
                            std::span<const Eigen::Vector2d> q_ref, std::size_t begin,
                            std::size_t end);
  void AddWheelErrors(const WheelErrors& w);

  /// Records tick k's formation error F = max_i ||p_i - s_i|| (m) and heading error
  /// max_i |wrap(yaw_i - yaw_i*)| (rad) on the true poses (ALGORITHM.md section 9).
  void RecordFormation(double error_m, double heading_error_rad);

  /// Fills the formation report: settle time (first tick after which F <= tol_m for good), final,
  /// largest and last-second RMS F, the largest heading error.
  void FinishFormation(double tol_m, model::FormationReport* f) const;

  /// Fills convergence_time, saturated_fraction, final_error, steady-state, reversal, slip,
  /// overshoot and crossing fields.
  void Finish(model::RunSummary* summary) const;

  double E0() const { return errors_.empty() ? 0.0 : errors_.front(); }

 private:
  double dt_, tau_max_, tol_;
  std::vector<double> errors_;
  std::vector<double> accel_errors_;
  std::vector<unsigned char> saturated_;
  std::vector<unsigned char> reversed_;
  double slip_max_ = 0.0, slip_sq_sum_ = 0.0;
  // overshoot and crossings: E0 and the error signs at tick 0, the side of the band each wheel
  // was last seen on (+-1; 0 before it left the band) and its crossing count
  bool have_e0_ = false;
  double wheel_e0_ = 0.0, overshoot_ = 0.0;
  std::vector<std::array<signed char, 2>> e0_sign_;  // -1, 0 or 1 per wheel
  std::vector<signed char> side_;
  std::vector<int> crossings_;
  int max_crossings_ = 0;
  std::vector<double> formation_errors_;  // F per tick (m), formation only
  double heading_error_max_ = 0.0;
};

/// The first tick index after which E <= tol E0 for the rest of the run; 0 when E0 = 0; nullopt
/// when the last tick is outside the band.
std::optional<std::int64_t> ConvergenceTick(const std::vector<double>& errors, double tol);

}  // namespace tocsim::sim

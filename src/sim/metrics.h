#pragma once
/// \file Per-tick records and what they add up to (ALGORITHM.md section 5).

#include <cstdint>
#include <optional>
#include <vector>

#include "model/run_summary.h"

namespace tocsim::sim {

/// Collects E(t), saturation and acceleration error on every tick, whatever the logging.
class Metrics {
 public:
  Metrics(double dt_s, double tau_max_Nm, double tol) : dt_(dt_s), tau_max_(tau_max_Nm), tol_(tol) {}

  /// Records tick k: E on the true speeds (rad/s), whether some motor sits at tau_max, the largest
  /// wheel-acceleration error |qdot_i - qdot_r| (rad/s^2; ignored at k = 0), the largest slip.
  void Record(double error, bool saturated, double accel_error, double slip_max, double slip_sq_mean);

  /// Records whether some wheel's torque reversed (chatter) between the previous tick and this one;
  /// call once per tick, alongside Record.
  void RecordReversal(bool reversed) { reversed_.push_back(reversed ? 1 : 0); }

  /// Fills convergence_time, saturated_fraction, final_error, steady-state, reversal and slip fields.
  void Finish(model::RunSummary* summary) const;

  double E0() const { return errors_.empty() ? 0.0 : errors_.front(); }

 private:
  double dt_, tau_max_, tol_;
  std::vector<double> errors_;
  std::vector<double> accel_errors_;
  std::vector<unsigned char> saturated_;
  std::vector<unsigned char> reversed_;
  double slip_max_ = 0.0, slip_sq_sum_ = 0.0;
};

/// The first tick index after which E <= tol E0 for the rest of the run; 0 when E0 = 0; nullopt
/// when the last tick is outside the band.
std::optional<std::int64_t> ConvergenceTick(const std::vector<double>& errors, double tol);

}  // namespace tocsim::sim

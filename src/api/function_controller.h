#pragma once
/// \file Controllers that the API's callers drive (private to src/api): a function called every
/// tick, and the torques of a caller who steps the run (tocsim::Simulation).

#include <array>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.h"
#include "tocsim/tocsim.h"

namespace tocsim::api {

/// Calls a ControlFn every tick. A non-finite torque or an exception stops the run: failure()
/// names the tick and robot, and thrown() keeps the exception for the caller to rethrow.
class FunctionController final : public control::Controller {
 public:
  FunctionController(ControlFn fn, std::string name, int n_robots, double dt_s);
  std::string name() const override { return name_; }
  void Compute(const control::TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override;
  std::optional<std::string> failure() const override { return failure_; }
  int failure_robot() const override { return failure_robot_; }
  /// The function threw tocsim::Interrupt: the run is interrupted, not stopped.
  bool interrupted() const override { return interrupted_; }
  std::exception_ptr thrown() const { return thrown_; }

 private:
  ControlFn fn_;
  std::string name_;
  double dt_s_;
  std::vector<double> q_, tau_, alpha_;
  std::vector<double> pose_, q_ref_, qdot_ref_;  ///< TickInput's flat pose (3n) and plan (2n)
  std::array<double, 5> leader_{};
  std::optional<std::string> failure_;
  int failure_robot_ = -1;
  bool interrupted_ = false;
  std::exception_ptr thrown_;
};

/// The text "tick K (t = T s), robot I: the controller returned tauR = nan" when one of the 2n
/// torques is not finite, else nothing.
std::optional<std::string> NonFiniteTorque(std::span<const double> tau, std::int64_t tick,
                                           double t_s);

/// Returns the torques its caller gave for this tick (tocsim::Simulation steps the tick loop
/// itself and sets them before each sim::TickLoop::Finish()).
class GivenController final : public control::Controller {
 public:
  GivenController(std::string name, int n_robots);
  std::string name() const override { return name_; }
  void Compute(const control::TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override;
  /// 2n torques and n gains (empty: 1) for the next Compute.
  void Give(std::span<const double> tau, std::span<const double> alpha);

 private:
  std::string name_;
  std::vector<double> tau_, alpha_;
};

}  // namespace tocsim::api

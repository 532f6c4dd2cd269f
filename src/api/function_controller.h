#pragma once
/// \file Controllers that the API's callers drive (private to src/api): a function called every
/// tick, and the hand-over to a caller who steps the run (tocsim::Simulation).

#include <array>
#include <condition_variable>
#include <exception>
#include <mutex>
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
  std::exception_ptr thrown_;
};

/// The text "tick K (t = T s), robot I: the controller returned tauR = nan" when one of the 2n
/// torques is not finite, else nothing.
std::optional<std::string> NonFiniteTorque(std::span<const double> tau, std::int64_t tick,
                                           double t_s);

/// Hands every tick to another thread and waits for its torques (tocsim::Simulation runs the
/// tick loop on a worker thread so that the loop stays the one function sim::Simulate).
class HandoverController final : public control::Controller {
 public:
  HandoverController(std::string name, int n_robots);
  std::string name() const override { return name_; }
  /// Worker side: publishes the tick, blocks until Give() or Cancel().
  void Compute(const control::TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override;
  std::optional<std::string> failure() const override { return failure_; }
  bool interrupted() const override { return closed_; }

  /// Caller side: blocks until the worker waits in Compute (true) or `finished` becomes true
  /// under the lock (false).
  bool AwaitTick(std::unique_lock<std::mutex>& lock, const bool& finished);
  /// Caller side, while the worker waits: the published tick.
  std::int64_t tick() const { return tick_; }
  double t_s() const { return t_s_; }
  const std::vector<double>& q() const { return q_; }
  /// Caller side: hands over 2n torques and n gains; the worker goes on.
  void Give(std::span<const double> tau, std::span<const double> alpha);
  /// Caller side: makes a waiting (or the next) Compute fail, so the run ends.
  void Cancel();

  std::mutex& mutex() { return mutex_; }
  std::condition_variable& cv() { return cv_; }

 private:
  std::string name_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool waiting_ = false, given_ = false, cancelled_ = false;
  bool closed_ = false;  ///< the worker saw Cancel(): read by the worker only
  std::int64_t tick_ = -1;
  double t_s_ = 0.0;
  std::vector<double> q_, tau_, alpha_;
  std::optional<std::string> failure_;
};

}  // namespace tocsim::api

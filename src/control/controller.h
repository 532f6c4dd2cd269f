#pragma once
/// \file The controller plugin interface: every tick, every robot's wheel speeds in, wheel torques
/// out. The tick loop, not the controller, clamps the torques to +-tau_max.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "model/diff_drive_params.h"
#include "model/graph.h"

namespace tocsim::control {

/// Fixed for a run. The graph outlives the controller.
struct ControlSetup {
  const model::Graph* graph = nullptr;
  model::DiffDriveParams params;  ///< the model the law believes (its C matrix)
  double tau_max_Nm = 1.0;
  double dt_s = 0.001;
  double gain = 1.0;       ///< k of eq. 20, resolved (never "auto" here)
  double alpha_max = 1.0;  ///< resolved cap on alpha; +inf for the raw law
};

/// What the controller sees at tick t.
struct TickInput {
  double t_s = 0.0;
  std::span<const Eigen::Vector2d> q;  ///< measured [wR, wL] of every robot (rad/s), noise included
  Eigen::Vector2d q_r = Eigen::Vector2d::Zero();     ///< reference wheel speeds (rad/s)
  Eigen::Vector2d qdot_r = Eigen::Vector2d::Zero();  ///< reference wheel accelerations (rad/s^2)
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The law's name as the world and the summary spell it.
  virtual std::string name() const = 0;
  /// Wheel torques for every robot this tick (N m), before the loop's clamp to +-tau_max, and the
  /// gain alpha each robot used. Spans have one entry per robot.
  virtual void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
                       std::span<double> alpha) = 0;
  /// Why the last Compute failed (a plugin's non-zero status), or nothing; the tick loop checks it
  /// after every Compute and stops the run with an internal error. Built-in laws never fail.
  virtual std::optional<std::string> failure() const { return std::nullopt; }
};

/// The built-in law names: consensus, timeopt, timeopt-local.
std::vector<std::string> BuiltinLaws();

/// Makes the built-in law `law`; a bad-input diagnostic for an unknown name.
core::Result<std::unique_ptr<Controller>> MakeBuiltinController(const std::string& law,
                                                                const ControlSetup& setup);

/// k = 1 / (dt max_i H_ii): the largest gain for which I - dt k H has no overshoot (ALGORITHM.md
/// sections 4 and 7). Used for `gain: auto` and, with alpha, for `alpha_max: auto`.
double NoOvershootGain(const model::Graph& graph, double dt_s);

}  // namespace tocsim::control

#pragma once
/// \file The controller plugin interface: every tick, every robot's wheel speeds in, wheel torques
/// out. The tick loop, not the controller, clamps the torques to +-tau_max.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/formation.h"
#include "core/diagnostic.h"
#include "model/diff_drive_params.h"
#include "model/graph.h"
#include "model/per_robot.h"
#include "model/tip_onsets.h"

namespace tocsim::core {
class WorkerPool;
}

namespace tocsim::control {

/// One robot of a heterogeneous team as its law sees it (README, "Heterogeneous teams").
struct RobotModel {
  model::DiffDriveParams params;  ///< its own: the URDF's scaled by its variation
  double tau_max_Nm = 1.0;        ///< its own torque limit
  /// r_i / r: the law sees its wheel speeds times this (the speeds the URDF's wheels would turn
  /// at at the same body velocity), so its C in the law's speeds is C_i / speed_scale
  double speed_scale = 1.0;
  model::TipTorques tip_onsets;  ///< relay on rigid bodies, as ControlSetup::tip_onsets
  model::MassInBase body;        ///< relay on rigid bodies, as ControlSetup::body
};

/// Fixed for a run. The graph outlives the controller.
struct ControlSetup {
  const model::Graph* graph = nullptr;
  model::DiffDriveParams params;  ///< the model the law believes (its C matrix)
  bool wheel_inertia = false;     ///< its C includes Iw (the world's model.wheel_inertia)
  double tau_max_Nm = 1.0;
  double dt_s = 0.001;
  double gain = 1.0;       ///< k of eq. 20, resolved (never "auto" here)
  double alpha_max = 1.0;  ///< resolved cap on alpha; +inf for the raw law
  /// The measurement noise on wheel speeds (1 sigma) and the torque disturbance the law is told
  /// of: controller.assumed_speed_std / assumed_torque_std, by default the world's noise.
  double speed_std_radps = 0.0;
  double torque_std_Nm = 0.0;
  bool slip_backoff = true;  ///< relay: learn a traction limit (ALGORITHM.md 8, step 4)
  /// relay: the torques per wheel (N m) at which the robot starts to pitch, from its support
  /// statics (model/tip_onsets.h); its mean wheel torque stays under them (ALGORITHM.md 8, step 5).
  /// Unset (no bound) where the plant cannot pitch: the factory sets them on a rigid-body engine.
  model::TipTorques tip_onsets;
  /// relay: the whole robot's mass and centre of mass in its base frame (model/tip_onsets.h), so
  /// that its slip test can take out what a pitching chassis costs the wheels (ALGORITHM.md 8,
  /// step 4). Unset (mass 0) where the plant cannot pitch; set with tip_onsets.
  model::MassInBase body;
  /// The run's formation, resolved (ALGORITHM.md section 9); empty without a `formation` block.
  /// With one, every law runs as the inner loop on the per-robot references TickInput::q_ref.
  std::shared_ptr<const Formation> formation;
  /// A heterogeneous team: robot i's own model, one per robot; empty when every robot is
  /// `params` with `tau_max_Nm` (then the fields above are every robot's).
  std::vector<RobotModel> robots;

  /// Robot i's model: its own, or the team's (params, tau_max, tip onsets and body above).
  RobotModel RobotAt(int i) const;
  /// Each robot's C (with Iw when wheel_inertia) in the speeds the law sees: C_i / speed_scale_i.
  model::PerRobot<Eigen::Matrix2d> LawC() const;
  /// Each robot's torque limit.
  model::PerRobot<double> TauMax() const;
};

/// The most doubles a law may put in one robot's message.
inline constexpr int kMaxMessageSize = 64;

/// What the controller sees at tick t.
struct TickInput {
  double t_s = 0.0;
  std::span<const Eigen::Vector2d> q;  ///< measured [wR, wL] of every robot (rad/s), noise included
  Eigen::Vector2d q_r = Eigen::Vector2d::Zero();     ///< reference wheel speeds (rad/s)
  Eigen::Vector2d qdot_r = Eigen::Vector2d::Zero();  ///< reference wheel accelerations (rad/s^2)
  /// Messages heard this tick (ALGORITHM.md section 8), sent by the in-neighbours at the previous
  /// tick: robot i's s-th in-neighbour (graph->in_neighbors(i)[s]) at offset
  /// (in_ptr[i] + s) * message_size(), message_size() doubles each; NaN where nothing was sent
  /// (always at tick 0). Empty when message_size() is 0.
  std::span<const double> inbox;
  /// Where robot i writes what it broadcasts to its out-neighbours this tick: message_size()
  /// doubles at offset i * message_size(), NaN-filled before Compute. Empty when message_size() is
  /// 0.
  std::span<double> outbox;
  /// The measured pose of every robot (the true pose plus noise.pose_std), world frame.
  std::span<const model::Pose2> pose{};
  /// Each robot's chassis pitch rate as its gyro reads it (rad/s, > 0 nose going down;
  /// model::RobotSample::pitch_rate_radps), without noise: the world's noise model has no gyro
  /// term. 0 on the ideal model; empty when the caller has no gyro (a law then reads 0).
  std::span<const double> pitch_rate{};
  /// With a formation: robot i's own wheel-speed reference q_i* (rad/s) and its rate qdot_i*
  /// ((q_i*(k) - q_i*(k-1)) / dt, 0 at tick 0), from the shared plan (every robot knows the
  /// schedule and the origin). Empty without a formation: then q_r is every robot's reference.
  std::span<const Eigen::Vector2d> q_ref{};
  std::span<const Eigen::Vector2d> qdot_ref{};
  /// With a formation: the virtual leader at this tick (what a pinned robot knows); else nullptr.
  const model::LeaderState* leader = nullptr;
  /// Threads a law may share its per-robot work on during Compute (the engine's, lent by the tick
  /// loop), or nullptr for the caller's thread alone. A law's result must not depend on them
  /// (kLawBlock, control/nominal_torques.h).
  core::WorkerPool* workers = nullptr;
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
  /// False when Compute never reads TickInput::pose (pitch_rate): the loop then leaves it empty
  /// and skips measuring it (at a million robots, copying both costs about a tenth of a tick).
  /// Plugins and the API's laws read both.
  virtual bool reads_pose() const { return true; }
  virtual bool reads_pitch_rate() const { return true; }
  /// The robot the failure is about (a non-finite value it returned), or -1 when it is none in
  /// particular (a status, a crash, a hang).
  virtual int failure_robot() const { return -1; }
  /// True when the failure is the caller ending the run (a tocsim::Simulation closed mid-run):
  /// an interrupt, which leaves the output folder as it was, not a stop, which writes it.
  virtual bool interrupted() const { return false; }
  /// Doubles in the message each robot broadcasts every tick, 0 .. kMaxMessageSize; 0 (no
  /// messages) unless the law talks. Fixed for the controller's life.
  virtual int message_size() const { return 0; }
};

/// Moves every robot's message from `outbox` (n * size) to its out-neighbours' slots in `inbox`
/// (graph.edge_count() * size), the layout of TickInput: what the tick loop does between ticks.
void DeliverMessages(const model::Graph& graph, int size, std::span<const double> outbox,
                     std::span<double> inbox);

/// The built-in law names: consensus, timeopt, timeopt-local, relay.
std::vector<std::string> BuiltinLaws();

/// Makes the built-in law `law`; a bad-input diagnostic for an unknown name.
core::Result<std::unique_ptr<Controller>> MakeBuiltinController(const std::string& law,
                                                                const ControlSetup& setup);

/// k = 1 / (dt max_i H_ii): the largest gain for which I - dt k H has no overshoot (ALGORITHM.md
/// sections 4 and 7). Used for `gain: auto` and, with alpha, for `alpha_max: auto`.
double NoOvershootGain(const model::Graph& graph, double dt_s);

}  // namespace tocsim::control

#pragma once
/// \file The tick loop: sense -> control -> clamp -> measure -> log -> actuate and step, and its
/// metrics; whole (Simulate) or a tick at a time (TickLoop).

#include <atomic>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "control/controller.h"
#include "core/diagnostic.h"
#include "engine/engine.h"
#include "model/run_summary.h"
#include "model/tick_view.h"
#include "model/world_spec.h"

namespace tocsim::sim {

/// The world's formation resolved for its law (the auto bandwidth sits below the inner law's
/// rate: ALGORITHM.md section 9); empty without a `formation` block.
std::shared_ptr<const control::Formation> ResolveRunFormation(const model::World& world);

struct SimOptions {
  /// Called now and then with the fraction done (0..1); may be empty.
  std::function<void(double)> progress;
  /// See every tick, in order.
  std::vector<model::TickObserver*> observers;
  /// When set and true, the run stops at the next tick with an internal diagnostic (Ctrl-C).
  const std::atomic<bool>* stop = nullptr;
  /// When set, asked at the start of every tick; true stops the run as `stop` does (a caller
  /// that must look for signals itself, such as Python's).
  std::function<bool()> poll_stop;
  /// When set, a run that stops at run time still fills this with what it measured, and
  /// summary.stop says why: an engine anomaly (wheelie, nose-dive, ...: up to and including the
  /// failing state, whose tick the observers saw last), an ideal-model NaN or a controller
  /// failure (up to the tick before). Simulate still returns the diagnostic.
  model::RunSummary* stopped_summary = nullptr;
};

/// The tick loop one tick at a time, split the way MuJoCo splits mj_step into mj_step1 and
/// mj_step2: Begin() senses tick tick() and exposes what a law sees (the measured speeds and
/// poses, the true state); Finish() asks the controller, clamps, measures, logs, and then
/// actuates and steps unless it was the last tick. A caller that sets the torques itself hands
/// the loop a controller that returns them. Begin and Finish alternate until done(); then
/// Summarize(). A failure from either ends the run (done() is true, nothing to summarize); a stop
/// the summary tells (SimOptions::stopped_summary) ends it with Ok, and Summarize() fills the
/// summary and returns the diagnostic. The references passed in must outlive the loop.
class TickLoop {
 public:
  TickLoop(const model::World& world, engine::Engine& engine, control::Controller& controller,
           const SimOptions& options);
  ~TickLoop();
  TickLoop(const TickLoop&) = delete;
  TickLoop& operator=(const TickLoop&) = delete;

  core::Status Begin();
  core::Status Finish();
  /// The run's summary once done() (wall time counts from the loop's construction).
  core::Result<model::RunSummary> Summarize();

  bool done() const;
  /// True between Begin() and Finish().
  bool begun() const;
  /// The tick begun (or to begin) and its time t = k dt.
  std::int64_t tick() const;
  double t_s() const;
  /// After Begin(): what the law sees (noise included) and the true state, one entry per robot.
  std::span<const Eigen::Vector2d> measured_speeds() const;
  /// Empty when neither the law (Controller::reads_pose) nor a formation reads the poses.
  std::span<const model::Pose2> measured_poses() const;
  std::span<const model::RobotSample> state() const;
  /// After Begin(): each robot's wheel-speed reference this tick (rad/s, normalised as the law's
  /// speeds): its q_i* with a formation, else one entry, q_r, every robot's.
  std::span<const Eigen::Vector2d> reference_speeds() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Runs the world for duration / dt ticks on `engine` under `controller` and measures it
/// (ALGORITHM.md sections 3 and 5). An internal diagnostic if the engine reports an anomaly
/// (see SimOptions::stopped_summary). Rigid-body engines add their report (summary.rigid).
core::Result<model::RunSummary> Simulate(const model::World& world, engine::Engine& engine,
                                         control::Controller& controller,
                                         const SimOptions& options);

/// Robot i's least time T*_i = ||C_i (q_r,i - q_i(0))||_inf / tau_max,i with its own C, wheel
/// speeds and torque limit (ALGORITHM.md section 5; the team's in a team of identical robots).
/// `wheel_inertia`: C_i includes the wheels' spin inertia (the plant's, for the bound).
double RobotLowerBound(const model::World& world, int i, bool wheel_inertia);

/// T* = max_i T*_i (ALGORITHM.md section 5).
double LowerBound(const model::World& world, bool wheel_inertia);

/// The information bound T_d = max_i (d_i dt + T*_i), d_i robot i's hops from the nearest pinned
/// robot (ALGORITHM.md section 8): no law whose information moves one hop per tick lands every
/// robot sooner in the worst case over references.
double InformationBound(const model::World& world, bool wheel_inertia);

}  // namespace tocsim::sim

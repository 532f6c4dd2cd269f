#pragma once
/// \file The engine interface: the ideal model and the rigid-body engine sit behind it, so the
/// controllers and the tick loop never know which one they drive.

#include <memory>
#include <span>
#include <string>

#include <Eigen/Core>

#include "core/diagnostic.h"
#include "model/rigid_report.h"
#include "model/tick_view.h"
#include "model/world_spec.h"

namespace tocsim::core {
class WorkerPool;
}

namespace tocsim::engine {

/// How an engine runs, as opposed to what it simulates: nothing here changes a result.
struct EngineOptions {
  /// Threads that step independent work (0: all hardware threads). A caller that runs several
  /// simulations in parallel (a sweep with -j > 1) sets 1 so that each run takes one core.
  int threads = 0;
};

class Engine {
 public:
  virtual ~Engine() = default;
  /// "ideal", "ideal+Iw" or "bullet".
  virtual std::string name() const = 0;
  virtual int size() const = 0;
  /// The true state of every robot now (one entry per robot).
  virtual void Sample(std::span<model::RobotSample> out) const = 0;
  /// Holds the wheel torques tau ([R, L] per robot, N m) over [t, t + dt) and advances by dt.
  /// Fails with an internal diagnostic naming the robot if the state turns invalid (NaN, flipped,
  /// airborne), saying what to change.
  virtual core::Status Step(std::span<const Eigen::Vector2d> tau, double dt_s) = 0;
  /// True when Sample() fills slip with measured values (rigid-body engines).
  virtual bool reports_slip() const { return false; }
  /// True when the plant always has the wheels' spin inertia Iw (rigid bodies), whatever the
  /// world's model.wheel_inertia says: its T* is then on C + Iw (ALGORITHM.md section 8).
  virtual bool simulates_wheel_inertia() const { return false; }
  /// What a rigid-body engine measured so far (anomaly, energy, support, contacts, warnings);
  /// nullptr for the ideal model. After Step() fails, anomaly says why.
  virtual const model::RigidReport* rigid_report() const { return nullptr; }
  /// The engine's threads (nullptr for one), which the tick loop borrows for its own per-robot
  /// work between the engine's calls (never during one).
  virtual core::WorkerPool* workers() const { return nullptr; }
};

/// The paper's model (ALGORITHM.md sections 1 and 3): exact zero-order-hold wheel-speed update and
/// accurate pose integration, with C from world.params (wheel inertia when the world asks).
std::unique_ptr<Engine> MakeIdealEngine(const model::World& world,
                                        const EngineOptions& options = {});

}  // namespace tocsim::engine

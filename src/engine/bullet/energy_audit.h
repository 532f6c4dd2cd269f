#pragma once
/// \file The Bullet engine's energy audit (private to src/engine/bullet/): each robot's state and
/// energy at the start of its island's tick, kept so the tick can be re-run, and the tick's balance
/// measured term by term: the motor work at the mid-step joint speed, the semi-implicit
/// integrator's own term, and the change of kinetic and potential energy (ALGORITHM.md section 8).
/// Each island's thread writes only its own robots' entries; the sums run in robot order.

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/bullet/island.h"
#include "model/rigid_report.h"

namespace tocsim::engine {

/// One multibody's full state, to re-run a tick.
struct BodyState {
  btTransform X_WP;
  btVector3 v, w;
  std::vector<double> q, qd;  ///< per Bullet link (one dof each; fixed links hold 0)
};

/// The audit's view of the world at the start of a tick, per robot.
struct TickStart {
  std::vector<BodyState> bodies;
  std::vector<double> energy_J, potential_J;  ///< kinetic + potential, and potential
  std::vector<Eigen::Vector2d> wheel_angle, slip;
};

/// One robot's energy balance over a tick (J).
struct TickEnergy {
  double work_J = 0.0;           ///< motor work at the mid-step joint speed
  double integrator_J = 0.0;     ///< tau h (w_end - w_start) / 2: the semi-implicit step's term
  double energy_change_J = 0.0;  ///< kinetic + potential
  double potential_change_J = 0.0;
};

/// Kinetic plus potential energy of one multibody (J); its potential part in *potential_J.
double MultiBodyEnergy(const btMultiBody& mb, double* potential_J = nullptr);

class TickAudit {
 public:
  /// Sizes the per-robot state for `robots` robots.
  void Resize(std::size_t robots);
  /// Saves the state and energy of `robots` (one island's) at the start of their tick, with their
  /// wheel slip now (slip_of(i) for robot i).
  void Save(std::span<const int> robots, std::span<const RobotHandles> handles,
            const std::function<Eigen::Vector2d(int)>& slip_of);
  /// Puts `robots` back in the state Save saw, kinematics and collider transforms updated.
  void Restore(std::span<const int> robots, std::span<const RobotHandles> handles) const;
  /// Each robot's balance over the tick just stepped in steps of h, and the energy the robots
  /// gained beyond the motor work (J). `right_sign`, `left_sign`: the URDF wheel axes' signs.
  double Created(std::span<const int> robots, std::span<const RobotHandles> handles,
                 std::span<const Eigen::Vector2d> tau, double right_sign, double left_sign,
                 double h);
  /// The created energy above which an island of `robots` is re-run: a floor, or a fraction of
  /// the energy they hold, whichever is larger.
  double RefineThreshold(std::span<const int> robots) const;
  /// The tick's balance, summed over all robots in robot order, into `audit` (the tick started
  /// at t_s).
  void Finish(double t_s, model::EnergyAudit* audit) const;

  const TickStart& start() const { return start_; }

 private:
  TickStart start_;
  std::vector<TickEnergy> robot_energy_;  // per robot, this tick
};

}  // namespace tocsim::engine

#pragma once
/// \file The formation layer (ALGORITHM.md section 9): the virtual leader, the slots it carries and
/// the Kanayama tracker that turns a slot and a measured pose into the robot's own wheel-speed
/// reference q_i*. Pure math, shared by the tick loop (the shared plan) and the `relay` law (which
/// learns the leader through messages).

#include <span>
#include <vector>

#include <Eigen/Core>

#include "model/diff_drive_params.h"
#include "model/formation_spec.h"

namespace tocsim::model {
struct World;
}  // namespace tocsim::model

namespace tocsim::control {

/// The formation of a run, resolved: shape, gains, the correction bounds the torque can deliver.
struct Formation {
  std::vector<Eigen::Vector2d> offsets;  ///< [forward, left] per robot in the leader frame (m)
  double bandwidth_radps = 2.0;          ///< w_n
  double damping = 0.7;                  ///< zeta
  double v_min_mps = 0.05;
  double v_bound_mps = 0.0;    ///< bound on the forward correction (m/s)
  double w_bound_radps = 0.0;  ///< bound on the turn-rate correction (rad/s)
  double tol_m = 0.02;
  double r_m = 0.0, b_m = 0.0;  ///< wheel radius and half separation
};

/// The Kanayama tracker with bounded corrections: the wheel-speed reference [wR*, wL*] (rad/s) that
/// steers a robot at `measured` onto `slot`.
Eigen::Vector2d TrackSlot(const Formation& f, const model::Slot& slot,
                          const model::Pose2& measured);

/// Resolves the world's formation block for a run whose inner law has the rate `inner_rate_hz`
/// (1/s): the auto bandwidth min(2, inner_rate / 2, sqrt(a_max / L)) and the correction bounds
/// a_max / (2 w_n), alpha_max / (2 w_n), a_max and alpha_max being what tau_max gives the body
/// on the model C (ALGORITHM.md section 9, "Authority").
Formation ResolveFormation(const model::World& world, double inner_rate_hz);

}  // namespace tocsim::control

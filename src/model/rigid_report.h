#pragma once
/// \file What a rigid-body engine measures beyond the robots' state: why a run stopped,
/// the energy audit, the weight the driven wheels carry at rest, contacts between robots, and the
/// warnings worth telling the user. Written to summary.json by io.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "model/warning.h"

namespace tocsim::model {

/// The physics behind a stop, so the message can give the remedy that fits.
enum class AnomalyKind {
  kWheelie,     ///< nose up: the drive torque lifted the driven wheels or the front support
  kNoseDive,    ///< nose down: a braking (backward) torque lifted the rear support
  kTipped,      ///< rolled or pitched past recovery without the drive torque pitching it that way
  kAirborne,    ///< no contact with anything: launched
  kNan,         ///< the ideal model's state became NaN or infinite
  kUnstable,    ///< the rigid-body state became non-finite or exploded: the step diverged
  kController,  ///< the controller failed (a plugin's status, crash or hang) or returned a
                ///< non-finite torque or alpha; not physics, but a stop all the same
};

/// "wheelie", "nose_dive", "tipped", "airborne", "nan", "unstable", "controller".
inline const char* AnomalyName(AnomalyKind kind) {
  switch (kind) {
    case AnomalyKind::kWheelie:
      return "wheelie";
    case AnomalyKind::kNoseDive:
      return "nose_dive";
    case AnomalyKind::kTipped:
      return "tipped";
    case AnomalyKind::kAirborne:
      return "airborne";
    case AnomalyKind::kNan:
      return "nan";
    case AnomalyKind::kUnstable:
      return "unstable";
    case AnomalyKind::kController:
      return "controller";
  }
  return "nan";
}

/// The robot and moment at which a run stopped before its duration (summary.json's `anomaly`).
struct Anomaly {
  AnomalyKind kind = AnomalyKind::kNan;
  int robot = 0;           ///< -1 when no one robot is to blame (a plugin that crashed)
  double t_s = 0.0;        ///< simulated time of the state that failed the check
  std::int64_t tick = 0;   ///< its tick: the trace holds the ticks before it (and, for physics,
                           ///< that failing state itself)
  double pitch_deg = 0.0;  ///< base pitch (> 0 nose down), roll (> 0 left side up), height (m)
  double roll_deg = 0.0;
  double z_m = 0.0;
  std::string detail;  ///< what happened and what to change, in one sentence or two
};

/// Energy bookkeeping over the run (J). Motor work is counted at the mid-step joint speed,
/// tau h (w_old + w_new) / 2 per step of h: the work the torque does on the discrete system.
/// The semi-implicit integrator turns the joint by h w_new, so tau times the turn is larger by
/// integrator_J = sum tau h (w_new - w_old) / 2 (1/2 dv M dv under the motor torque): an artefact
/// of the step, not energy lost, reported apart. What is left of the motor work after the change
/// of kinetic and potential energy was dissipated (friction, rolling resistance, impacts).
struct EnergyAudit {
  double motor_work_J = 0.0;
  double integrator_J = 0.0;  ///< the semi-implicit step's term, beside the motor work
  double kinetic_change_J = 0.0;
  double potential_change_J = 0.0;
  double dissipated_J = 0.0;     ///< motor_work - kinetic_change - potential_change
  double created_max_J = 0.0;    ///< largest energy gained beyond the motor work in one tick (>= 0)
  double created_max_t_s = 0.0;  ///< start of that tick
  std::int64_t created_ticks = 0;   ///< ticks that gained more than 1e-5 J beyond the motor work
  std::int64_t refined_ticks = 0;   ///< ticks re-run with substeps (slip reversed in them)
  double refine_wall_time_s = 0.0;  ///< wall time spent re-running them
};

/// One robot's support after settling at rest, before the first tick.
struct Support {
  double wheel_load_fraction = 0.0;  ///< share of the robot's weight on its two driven wheels
  double slip_torque_Nm = 0.0;       ///< mu N r of the less loaded wheel: it slips above this
  /// The least time to the reference's forward speed with each wheel's ground force at most mu
  /// times its load, load transfer onto the casters included (s); T*_i (C + Iw) if longer.
  /// Exact for a straight line on one caster, a guide with a turn or two casters (README).
  double traction_time_s = 0.0;
};

/// Contacts between robots over the run.
struct RobotContacts {
  std::int64_t count = 0;           ///< contact events: a pair starting to touch
  std::optional<double> first_t_s;  ///< first touch (s)
  double max_impulse_Ns = 0.0;      ///< largest normal impulse between two robots in one tick
  double max_force_N = 0.0;         ///< that, over the tick: the largest tick-averaged force
  std::vector<std::pair<int, int>>
      pairs;  ///< the pairs that touched, {i < j}, in first-touch order
};

/// Everything above for one run.
struct RigidReport {
  std::optional<Anomaly> anomaly;
  EnergyAudit energy;
  std::vector<Support> support;  ///< one per robot
  /// max_i (d_i dt + traction_time_i): T_d with each robot's traction-limited time (s)
  double traction_bound_s = 0.0;
  RobotContacts contacts;
  std::vector<Warning> warnings;  ///< the engine's, each once, in the order they arose
};

}  // namespace tocsim::model

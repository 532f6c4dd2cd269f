#pragma once
/// \file A validated world: what the YAML file says, plus the robot and graph it compiles to.
/// Read-only once built (the MuJoCo mjModel idea); mutable state lives in the engines.

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/diff_drive_params.h"
#include "model/formation_spec.h"
#include "model/graph.h"
#include "model/per_robot.h"
#include "model/robot_description.h"
#include "model/world_override.h"

namespace tocsim::model {

/// One piece of the leader's piecewise-constant reference, in force from t_s on.
struct ReferenceSegment {
  double t_s = 0.0;
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

/// Initial pose and body velocity of one robot.
struct InitialState {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  double v_mps = 0.0, omega_radps = 0.0;
};

/// The controller block of the world. gain and alpha_max "auto" are resolved by the sim.
struct ControllerSpec {
  std::string law = "timeopt";  ///< the built-in law (model/law.h); empty when plugin_path is set
  /// The law as the world names it: law, or "plugin" when a plugin is the law (the API's
  /// World::law(), trace.h5's law attribute, the HUD of run --video).
  std::string label() const { return plugin_path.empty() ? law : "plugin"; }
  std::string plugin_path;      ///< shared library (resolved against the world file), or a bare
                                ///< plugin name (no '/') that the loader looks up
  bool plugin_isolate = false;  ///< run the plugin in a child process (control/isolated_plugin.h)
  double plugin_deadline_s = 1.0;  ///< isolated plugin: longest a tick may take (s)
  bool gain_auto = false;
  double gain = 1.0;  ///< k of eq. 20 when not auto
  enum class AlphaMax { kAuto, kValue, kInf } alpha_max_mode = AlphaMax::kAuto;
  double alpha_max_value = 0.0;
  /// The noise the law assumes (its filter and slip margins); unset: the world's `noise` block.
  std::optional<double> assumed_speed_std_radps, assumed_torque_std_Nm;
};

struct NoiseSpec {
  std::uint64_t seed = 1;
  double speed_std_radps = 0.0;  ///< added to the wheel speeds the controller sees
  double torque_std_Nm = 0.0;    ///< added to the applied torque after the clamp
  double pose_std_m = 0.0;       ///< added to the x and y a law sees (m)
  double pose_std_rad = 0.0;     ///< added to the yaw a law sees (rad)
};

/// Ground contact defaults for links whose URDF gives none (rigid-body engine only).
struct GroundSpec {
  double friction = 1.0;
  double rolling_friction = 0.0;
  double spinning_friction = 0.0;
  double restitution = 0.0;
};

/// Rigid-body engine settings (ignored by the ideal engine).
struct BulletSpec {
  int solver_iterations = 50;  ///< the cap on Gauss-Seidel sweeps per step
  /// The solver stops before the cap once no constraint row changed a velocity by more than this
  /// in the last sweep (m/s; Bullet's least-squares residual threshold is its square). 0: always
  /// run the cap. The default keeps every closed-form test at its tolerance (README, speed).
  double solver_tolerance_mps = 1.0e-6;
  int substeps = 1;          ///< physics steps per control tick (torque held across them)
  double contact_erp = 0.2;  ///< contact error reduction
  double max_joint_speed_radps = 1.0e4;
  /// Friction coefficient between two robots' links (their bumpers): 0, frictionless, keeps
  /// symmetric pushes symmetric (README, "Contact between robots").
  double robot_friction = 0.0;
  /// Substeps per substep for a tick re-run because slip reversed in it or it gained energy
  /// beyond the motor work (the energy audit); 0 turns the re-run off.
  int refine_substeps = 20;
};

/// One robot's departures from the team's URDF and limits (README, "Heterogeneous teams"): the
/// keys robots[].mass_scale, wheel_radius_scale, tau_max and friction.
struct RobotVariation {
  double mass_scale = 1.0;           ///< every link's mass and inertia tensor times this
  double wheel_radius_scale = 1.0;   ///< the wheels' collision radius times this (mass kept)
  std::optional<double> tau_max_Nm;  ///< this robot's torque limit; unset: the world's tau_max
  std::optional<double> friction;    ///< its links' ground friction; unset: ground.friction
  bool operator==(const RobotVariation&) const = default;
};

/// A value the world file gave as a distribution, drawn for this run (io/world_random.h).
struct DrawnValue {
  std::string key;  ///< the concrete key: "tau_max", "robots[3].v"
  double value = 0.0;
  std::string distribution;  ///< as written out: "uniform [0, 0.2]"
};

/// `output.trace`: the trace's file format, or no trace.
enum class TraceFormat { kCsv, kHdf5, kNone };

struct WorldSpec {
  std::string file;  ///< the world file as given (for diagnostics)
  std::string name;
  std::string robot_urdf;  ///< path resolved against the world file's folder
  std::string robot_urdf_as_written;
  std::string left_joint, right_joint;  ///< empty: by name (contains "left" / "right")
  double tau_max_Nm = 1.0;
  double duration_s = 1.0;
  double dt_s = 0.001;
  int log_every = 1;
  TraceFormat trace_format = TraceFormat::kCsv;
  std::vector<ReferenceSegment> reference;  ///< sorted by t_s, first at t = 0
  ControllerSpec controller;
  std::vector<InitialState> robots;
  /// One per robot when some robot has a variation key, else empty: every robot is the URDF's
  /// and has the world's tau_max and ground.friction.
  std::vector<RobotVariation> variations;
  NoiseSpec noise;
  double tol = 0.02;  ///< convergence band, fraction of E0
  /// model.wheel_inertia: the model adds each wheel's spin inertia Iw to c1 (the law's C and the
  /// ideal engine's). The one place this choice is stored; DiffDriveParams::C takes it.
  bool wheel_inertia = false;
  GroundSpec ground;
  BulletSpec bullet;
  std::string engine = "ideal";
  // graph as written, for the summary and renders
  std::string topology = "complete";
  bool directed = false;
  std::vector<Edge> edges;  ///< expanded directed edges {i, j}: j receives i
  std::vector<int> pinned{0};
  FormationSpec formation;  ///< the `formation` block (ALGORITHM.md section 9); off when absent
  /// The values drawn at random, in the order drawn (empty: the world has no distribution);
  /// the run folder's world.yaml holds them as plain values.
  std::vector<DrawnValue> drawn;
  std::string source_text;  ///< the YAML that ran (overrides applied), kept in the run folder
  /// The line of each key that errors found after reading point at (`robot`, `robots`, `graph`,
  /// `controller.law`, `controller.plugin`: a missing URDF, a far start, an unreachable robot, an
  /// unknown law, a plugin that does not load); a key not in the file has none.
  std::map<std::string, int> key_lines;
  WorldOverrides overrides;  ///< applied to the file before it was read, for later diagnostics

  /// The line of `key` in the world file, or 0 when it is not there.
  int LineOf(const std::string& key) const;
  /// The reference segment in force at time t.
  const ReferenceSegment& ReferenceAt(double t_s) const;
  /// Number of control ticks: round(duration / dt).
  std::int64_t tick_count() const;
};

/// Everything a run needs, compiled and checked: the spec, the robot, its parameters, the graph.
struct World {
  WorldSpec spec;
  RobotDescription robot;
  DiffDriveParams params;  ///< the URDF's robot: every robot's, unless the team is heterogeneous
  Graph graph;
  /// A heterogeneous team (spec.variations): robot i's parameters (params scaled by its
  /// variation) and torque limit, one per robot; empty when the robots are identical.
  std::vector<DiffDriveParams> robot_params;
  std::vector<double> robot_tau_max_Nm;

  int n_robots() const { return graph.size(); }
  bool heterogeneous() const { return !robot_params.empty(); }
  /// Robot i's parameters and torque limit: its own in a heterogeneous team, else the team's.
  const DiffDriveParams& ParamsOf(int i) const;
  double TauMaxOf(int i) const;
  /// r_i / r: robot i's wheel radius over the URDF's. A robot's wheel speeds times it are the
  /// speeds the URDF's wheels would turn at at the same body velocity ("normalised" wheel speeds:
  /// what the laws and E compare, README "Heterogeneous teams"); 1 in a team of identical wheels.
  double SpeedScaleOf(int i) const;
  /// Whether some robot's wheels differ from the URDF's (then the loop normalises wheel speeds).
  bool wheel_radii_differ() const;
  const std::string& robot_urdf_path() const { return spec.robot_urdf; }
  /// q_r at time t (rad/s), from the reference's (v, omega).
  Eigen::Vector2d ReferenceWheelSpeeds(double t_s) const;
};

/// Fills world->robot_params and robot_tau_max_Nm from spec.variations (empty: identical robots,
/// nothing to fill) and world->params.
void ResolveVariations(World* world);

/// fn(i) for every robot of a heterogeneous team, or fn(0) once for a team of identical robots.
template <typename Fn>
auto PerRobotOf(const World& world, const Fn& fn) -> PerRobot<decltype(fn(0))> {
  using T = decltype(fn(0));
  if (!world.heterogeneous()) return PerRobot<T>(fn(0));
  std::vector<T> each;
  each.reserve(world.robot_params.size());
  for (int i = 0; i < static_cast<int>(world.robot_params.size()); ++i) each.push_back(fn(i));
  return PerRobot<T>(std::move(each));
}

}  // namespace tocsim::model

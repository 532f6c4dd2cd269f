// SPDX-License-Identifier: Apache-2.0
#pragma once
/// \file The tocsim C++ API for programs that embed the simulator (the library tocsim::tocsim):
/// load a world, run it in memory or into a run folder, drive it tick by tick with your own
/// torques, read a run folder back. Only the standard library appears here; Eigen, Bullet and
/// the rest stay private to the library. Units are SI. Wheel quantities of all robots are flat
/// arrays [wR0, wL0, wR1, wL1, ...], as in the plugin ABI (tocsim/tocsim_plugin.h).
///
/// Every function reports failure by throwing tocsim::Error, whose what() is the line the
/// command line prints (`file:line: error: key: what is wrong`).

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tocsim {

/// The library's version, "MAJOR.MINOR.PATCH" (the package's version).
std::string Version();

/// A failure: bad input (a world, a value, a run folder; exit code 2 on the command line) or a
/// failed run (a simulation anomaly, a controller that failed, I/O; exit code 1).
class Error : public std::runtime_error {
 public:
  enum class Kind { kBadInput, kSimulation };
  Error(Kind kind, std::string file, int line, std::string key, const std::string& what);
  Kind kind() const { return kind_; }
  /// The file the error is in, as the caller spelled it; empty when there is none.
  const std::string& file() const { return file_; }
  /// 1-based line in file(); 0 when unknown.
  int line() const { return line_; }
  /// The dotted world key, such as `graph.edges[2]`; empty when there is none.
  const std::string& key() const { return key_; }
  /// 2 for bad input, 1 for a failed run (the command line's exit codes).
  int exit_code() const { return kind_ == Kind::kBadInput ? 2 : 1; }

 private:
  Kind kind_;
  std::string file_;
  int line_;
  std::string key_;
};

/// A run stopped as Ctrl-C stops `tocsim run`: nothing is written. Thrown by Run() when
/// RunOptions::interrupt said stop, and rethrown by Run() when a ControlFn threw it (a law that
/// wants the run interrupted rather than failed).
class Interrupt : public std::runtime_error {
 public:
  Interrupt() : std::runtime_error("interrupted; no output was written") {}
};

/// Overrides of a world's keys, as `tocsim run --set KEY=VALUE`: KEY a dotted path into the
/// world file (`graph.topology`), VALUE read as YAML (`0.05`, `ring`, `[0, 2]`).
using Settings = std::vector<std::pair<std::string, std::string>>;

/// The paper's robot parameters (ALGORITHM.md section 1).
struct RobotParams {
  double m_kg = 0, J_kgm2 = 0, r_m = 0, b_m = 0;
  double c1 = 0, c2 = 0;  ///< kg m^2, paper eq. 10 (c1 includes Iw when the world asks)
  double Iw_kgm2 = 0;     ///< one wheel's spin inertia
};

/// A loaded, checked world. Cheap to copy (shared, immutable).
class World {
 public:
  /// Reads the world file and its robot with `settings` applied; throws Error (bad input) naming
  /// the file, line and key.
  static World Load(const std::filesystem::path& path, const Settings& settings = {});
  /// A world from YAML text (as a world file holds) that claims to live at `path`: errors name
  /// `path` and the line in the text, and a relative `robot:` is relative to path's folder.
  static World FromText(const std::string& yaml_text, const std::filesystem::path& path,
                        const Settings& settings = {});
  /// The YAML that loads this world again (settings applied): FromText(source_text(), file())
  /// gives the same world (pickling in Python).
  std::string source_text() const;

  std::string name() const;
  std::string file() const;
  int n_robots() const;
  double tau_max_Nm() const;
  double dt_s() const;
  double duration_s() const;
  /// Control ticks of a run: round(duration / dt); a trace has ticks() + 1 samples.
  std::int64_t ticks() const;
  int log_every() const;
  /// The world's law ("timeopt", ..., or "plugin") and engine ("ideal" or "bullet").
  std::string law() const;
  std::string engine() const;
  /// The URDF's robot: every robot's, unless the team is heterogeneous.
  RobotParams params() const;
  /// Robot i's own parameters and torque limit (README, "Heterogeneous teams"); the team's when
  /// its robots are identical. With wheels that differ, a law's wheel speeds are normalised
  /// (times r_i / r) and its c1, c2 for robot i are params(i)'s divided by r_i / r.
  RobotParams params(int robot) const;
  double tau_max_Nm(int robot) const;
  /// Directed edges {i, j}: robot j receives robot i's wheel speeds; sorted by j, then i.
  std::vector<std::pair<int, int>> edges() const;
  /// The robots that see the reference.
  std::vector<int> pinned() const;
  /// The reference wheel speeds q_r = [wR, wL] (rad/s) at time t.
  std::array<double, 2> reference(double t_s) const;
  /// Convergence band, as a fraction of E0.
  double tol() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit World(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

/// A trace in memory: the columns of trace.csv, each with rows() x n_robots values, row-major
/// (value of robot i at logged sample s: column(name)[s * n_robots + i]).
struct Trace {
  std::vector<std::string> names;            ///< trace.csv's header, in order
  std::vector<std::vector<double>> columns;  ///< one per name
  std::int64_t rows = 0;                     ///< logged samples
  int n_robots = 0;
  /// The column `name`; throws Error (bad input) when the trace has none.
  const std::vector<double>& column(const std::string& name) const;
};

/// A finished run: summary.json's text and, when asked for, the trace.
struct RunResult {
  std::string summary_json;
  Trace trace;
};

/// What a law of your own sees at one tick.
struct TickInput {
  std::int64_t tick = 0;
  double t_s = 0;
  std::span<const double> q;       ///< 2n measured wheel speeds (rad/s), noise included
  std::array<double, 2> q_r{};     ///< reference wheel speeds (rad/s)
  std::array<double, 2> qdot_r{};  ///< reference wheel accelerations (rad/s^2)
  /// 3n doubles, always given: the measured pose of robot i (the true pose plus noise.pose_std)
  /// at 3i: x (m), y (m), yaw (rad), world frame.
  std::span<const double> pose{};
  /// With a `formation` block (ALGORITHM.md section 9), 2n doubles each: robot i's own
  /// wheel-speed reference q_i* [wR*, wL*] (rad/s) from the shared plan at 2i, and its rate
  /// (q_i*(k) - q_i*(k-1)) / dt (rad/s^2, 0 at tick 0). Empty without a formation.
  std::span<const double> q_ref{};
  std::span<const double> qdot_ref{};
  /// With a formation, 5 doubles: the virtual leader's x (m), y (m), yaw (rad) and the reference
  /// twist in force v (m/s), omega (rad/s). Empty without a formation.
  std::span<const double> leader{};
};

/// A law of your own: writes 2n torques (N m) and n gains alpha (preset to 1, logged in the
/// trace). The loop clamps the torques to +-tau_max. A NaN or infinite torque stops the run
/// (Error naming the tick and robot); an exception thrown here stops the run and is rethrown
/// by Run().
using ControlFn =
    std::function<void(const TickInput& in, std::span<double> tau, std::span<double> alpha)>;

struct RunOptions {
  std::string law;            ///< a built-in law instead of the world's; empty: the world's
  std::string engine;         ///< "ideal" or "bullet" instead of the world's; empty: the world's
  std::filesystem::path out;  ///< the run folder to write (as `tocsim run --out`); empty: none
  ControlFn controller;       ///< your own law (overrides `law`); empty: a built-in law
  std::string controller_name = "custom";  ///< the law's name in the summary, with controller
  bool keep_trace = true;                  ///< fill RunResult::trace
  /// When set, asked at the start of every tick on the run's thread; true stops the run, which
  /// writes nothing and throws Interrupt (a caller that looks for signals itself, as Python).
  std::function<bool()> interrupt;
};

/// Runs the world to its duration. Nothing is written unless options.out is set, and then only
/// when the run succeeds. Throws Error.
RunResult Run(const World& world, const RunOptions& options = {});

/// Runs every world (each as Run(worlds[i], options), options.out and options.controller unset)
/// on `threads` threads (0: all cores), each run on one core. The results are those of Run(), in
/// order, whatever the thread count. Throws the first run's Error (by index) when runs fail.
std::vector<RunResult> RunMany(const std::vector<World>& worlds, const RunOptions& options = {},
                               int threads = 0);

/// Reads a run folder written by `tocsim run` (summary.json and trace.csv). Throws Error.
RunResult ReadRun(const std::filesystem::path& dir);

/// A run you drive tick by tick: read the wheel speeds, pass torques to Step(). The same loop as
/// Run() (the same noise, clamp, metrics and trace), so the same torques give the same trace.
/// Step() is called ticks() + 1 times: the last call gives the torques logged with the final
/// state (they are not applied). Step() runs the tick on the caller's thread; a Step() while
/// another thread's Step() on the same Simulation is under way throws Error (kSimulation).
class Simulation {
 public:
  struct Options {
    std::string engine;         ///< empty: the world's
    std::filesystem::path out;  ///< run folder written when the run ends; empty: none
    bool keep_trace = true;
    std::string controller_name = "custom";  ///< the law's name in the summary
  };
  explicit Simulation(const World& world, const Options& options);
  explicit Simulation(const World& world) : Simulation(world, Options{}) {}
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const World& world() const;
  /// The tick to be stepped next (0 .. ticks()), and its time (s).
  std::int64_t tick() const;
  double t_s() const;
  /// True once the last tick has been stepped (the run is over).
  bool done() const;
  /// 2n measured wheel speeds at this tick (rad/s, noise included): what a law sees (with wheels
  /// that differ, each robot's times its r_i / r: README, "Heterogeneous teams"). Stays at the
  /// same address for the whole run; the values change with each Step().
  std::span<const double> wheel_speeds() const;
  /// The true state of robot i at this tick: {x (m), y (m), yaw (rad), v (m/s), omega (rad/s)}.
  std::array<double, 5> pose(int i) const;
  /// pose(i) of every robot, 5n doubles (robot i at 5i); the same address for the whole run.
  std::span<const double> poses() const;
  /// Each robot's wheel-speed reference at this tick, 2n doubles [wR*, wL*] at 2i (rad/s, as the
  /// law's speeds): its slot's q_i* with a formation, else q_r for every robot; error() is
  /// measured against it. The same address for the whole run.
  std::span<const double> references() const;
  /// E at this tick: max_i ||q_i - q_i*||_inf on the true wheel speeds (rad/s), q_i* each robot's
  /// reference (its slot's with a formation, else q_r): the trace's E for this tick.
  double error() const;
  /// Holds 2n torques (N m) over this tick and advances; `alpha` (n values, empty: 1) is logged.
  /// Returns how many of the 2n torques were clamped to +-tau_max. Throws Error for a NaN or
  /// infinite torque (nothing happens then), when the run failed, or when it is done.
  int Step(std::span<const double> tau, std::span<const double> alpha = {});
  /// The finished run; throws Error unless done().
  const RunResult& result() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tocsim

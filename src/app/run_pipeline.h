#pragma once
/// \file The command line's side of a run: flags as world overrides, the signal flags, the
/// exit code of a diagnostic; shared by run, compare, sweep and paper.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/diagnostic.h"
#include "model/run_summary.h"
#include "model/world_spec.h"
#include "run/run_world.h"

namespace tocsim::app {

/// Command-line overrides of the world's own settings; unset ones keep the world's value. Each
/// spelled flag is a spelling of `--set` (ToWorldOverrides), checked by the world reader.
struct RunOverrides {
  std::optional<std::string> law;        ///< --law: controller.law (drops controller.plugin)
  std::optional<std::string> gain;       ///< --gain: controller.gain, a number or "auto"
  std::optional<std::string> alpha_max;  ///< --alpha-max: "auto", "inf" or a positive number
  std::optional<std::string> engine;     ///< --engine
  std::optional<double> duration_s;      ///< --duration
  std::optional<double> dt_s;            ///< --dt
  std::optional<std::uint64_t> seed;     ///< --seed: noise.seed
  std::optional<int> log_every;          ///< --log-every
  std::optional<bool> wheel_inertia;     ///< --wheel-inertia: model.wheel_inertia
  std::vector<std::string> set;          ///< --set KEY=VALUE, in order, after the flags above
};

/// The overrides as patches of the world's YAML: the spelled flags first, then each --set. Fails
/// (bad input) on a --set without '='.
core::Result<model::WorldOverrides> ToWorldOverrides(const RunOverrides& overrides);

/// Reads the world with the overrides applied before it is checked (io::LoadWorld).
core::Result<model::World> LoadWorldWithOverrides(const std::string& path,
                                                  const RunOverrides& overrides);

/// Adds `--set KEY=VALUE` (repeatable) to a command that reads a world.
void AddSetOption(CLI::App* cmd, std::vector<std::string>* set);

/// A run into its folder (run/run_world.h), the command line's way: stopped by a signal
/// (g_interrupted) unless the request names another stop.
struct RunRequest : run::RunRequest {};
core::Result<model::RunSummary> RunWorld(const model::World& world, const RunRequest& request);

/// Set by SIGINT / SIGTERM (installed by main); runs stop at the next tick and leave no output.
extern std::atomic<bool> g_interrupted;
/// Set by commands that may exit at once on a signal while no output is being written (loading,
/// checking): `tocsim run`. Commands that wait for child processes leave it false, so they stop
/// their children and report what finished.
extern std::atomic<bool> g_exit_when_idle;

/// Prints a diagnostic to stderr and returns its exit code.
int Report(const core::Diagnostic& d);

/// The default output folder: runs/<world name>/.
std::filesystem::path DefaultOutDir(const model::World& world);

}  // namespace tocsim::app

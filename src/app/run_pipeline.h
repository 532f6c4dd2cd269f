#pragma once
/// \file One run from a world file to its output folder; shared by run, compare and paper.

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "model/run_summary.h"
#include "model/tick_view.h"
#include "model/world_spec.h"

namespace tocsim::app {

/// Command-line overrides of the world's own settings; unset ones keep the world's value.
struct RunOverrides {
  std::optional<std::string> law;
  std::optional<std::string> gain;  ///< a number or "auto"
  std::optional<std::string> alpha_max;  ///< "auto", "inf" or a positive number
  std::optional<std::string> engine;
  std::optional<double> duration_s;
  std::optional<double> dt_s;
  std::optional<std::uint64_t> seed;
  std::optional<int> log_every;
  std::optional<bool> wheel_inertia;
};

/// Reads the world and applies the overrides (checked like the file's own values).
core::Result<model::World> LoadWorldWithOverrides(const std::string& path,
                                                  const RunOverrides& overrides);

struct RunRequest {
  std::filesystem::path out_dir;  ///< created if missing
  bool write_trace = true;
  bool quiet = false;
  std::vector<model::TickObserver*> extra_observers;  ///< video recorder, comparisons
};

/// Runs the world and writes trace.csv, summary.json, robot.urdf and world.yaml into out_dir.
core::Result<model::RunSummary> RunWorld(const model::World& world, const RunRequest& request);

/// Set by SIGINT / SIGTERM (installed by main); runs stop at the next tick and leave no output.
extern std::atomic<bool> g_interrupted;

/// Prints a diagnostic to stderr and returns its exit code.
int Report(const core::Diagnostic& d);

/// The default output folder: runs/<world name>/.
std::filesystem::path DefaultOutDir(const model::World& world);

}  // namespace tocsim::app

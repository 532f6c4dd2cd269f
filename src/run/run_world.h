#pragma once
/// \file One run from a loaded world into its run folder (trace.csv or trace.h5, summary.json,
/// robot.urdf, world.yaml), whole or not at all: what `tocsim run`, compare, sweeps and the C++ and
/// Python APIs share. No command line here (the CLI's flags and signal handler stay in src/app).

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "control/controller.h"
#include "core/diagnostic.h"
#include "core/staged_folder.h"
#include "engine/engine.h"
#include "model/run_summary.h"
#include "model/tick_view.h"
#include "model/world_spec.h"

namespace tocsim::io {
class TraceOutput;
}

namespace tocsim::run {

struct RunRequest {
  std::filesystem::path out_dir;  ///< created if missing
  /// False: no trace whatever the world's `output.trace` says (a sweep's `keep: summary`).
  bool write_trace = true;
  /// No progress lines on stderr.
  bool quiet = false;
  /// Also write profile.json (the loop's wall time by phase, io::ProfileJson) into out_dir.
  bool write_profile = false;
  /// How the engine runs: engine_options.threads = 1 keeps a run on one core (a parallel sweep sets
  /// it); 0 (default) uses all cores. Never changes the result.
  engine::EngineOptions engine_options;
  std::vector<model::TickObserver*> extra_observers;  ///< video recorder, comparisons
  /// When set, used instead of the world's law / engine (the C++ and Python APIs); not owned.
  control::Controller* controller = nullptr;
  engine::Engine* engine = nullptr;
  /// When set and true (a signal), the run stops at the next tick and writes nothing.
  const std::atomic<bool>* stop = nullptr;
  /// When set, asked every tick; true stops the run as `stop` does.
  std::function<bool()> poll_stop;
};

/// A run folder being written beside its final place (core::StagedFolder): the trace writer is
/// an observer of the tick loop, and Close() writes the rest and swaps the folder in. Destroyed
/// without Close(), it leaves out_dir as it was. For callers that step the loop themselves.
class RunFolder {
 public:
  /// Opens the staging folder and its trace (the world's `output.trace`) for a run of `world`
  /// (which must outlive the folder) on an engine that reports slip or not.
  static core::Result<std::unique_ptr<RunFolder>> Open(const model::World& world,
                                                       const RunRequest& request,
                                                       bool reports_slip);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  /// The observers to hand the tick loop (the trace writer, then the request's extra ones).
  std::vector<model::TickObserver*> observers() const;
  /// After the loop: `summary` is Summarize()'s result and `stopped` the stopped summary it
  /// filled (stop set when the run stopped at run time). Writes the folder for a finished run
  /// and for a stop (then returns the stop's diagnostic, saying where the outputs are); writes
  /// nothing for any other failure or when the request's stop is set.
  core::Result<model::RunSummary> Close(core::Result<model::RunSummary> summary,
                                        const model::RunSummary& stopped);

 private:
  RunFolder(const model::World& world, const RunRequest& request);
  const model::World& world_;
  RunRequest request_;
  std::unique_ptr<core::StagedFolder> folder_;
  std::unique_ptr<io::TraceOutput> trace_;  // null: no trace (`output.trace: none`)
};

/// Runs the world and writes its trace, summary.json, robot.urdf and world.yaml into out_dir.
core::Result<model::RunSummary> RunWorld(const model::World& world, const RunRequest& request);

}  // namespace tocsim::run

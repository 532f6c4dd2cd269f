#include "run/run_world.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "factory/factory.h"
#include "io/run_folder.h"
#include "io/trace_writer.h"
#include "run/progress.h"
#include "sim/simulation.h"

namespace tocsim::run {

namespace {

// the caller's engine, or the world's (owned by *own)
core::Result<engine::Engine*> EngineFor(const model::World& world, engine::Engine* given,
                                        const engine::EngineOptions& options,
                                        std::unique_ptr<engine::Engine>* own) {
  if (given != nullptr) return given;
  auto made = factory::MakeEngine(world, world.spec.engine, options);
  if (!made) return made.error();
  *own = std::move(*made);
  return own->get();
}

// the caller's controller, or the world's law (owned by *own)
core::Result<control::Controller*> ControllerFor(const model::World& world,
                                                 control::Controller* given,
                                                 std::unique_ptr<control::Controller>* own) {
  if (given != nullptr) return given;
  auto made = factory::MakeController(world);
  if (!made) return made.error();
  *own = std::move(*made);
  return own->get();
}

}  // namespace

RunFolder::RunFolder(const model::World& world, const RunRequest& request)
    : world_(world), request_(request) {}

RunFolder::~RunFolder() = default;

core::Result<std::unique_ptr<RunFolder>> RunFolder::Open(const model::World& world,
                                                         const RunRequest& request,
                                                         bool reports_slip) {
  std::unique_ptr<RunFolder> out(new RunFolder(world, request));
  // the whole folder is written beside the final one and swapped in at the end
  // (core/staged_folder.h)
  auto folder = core::StagedFolder::Open(request.out_dir, io::RunOwnedFiles());
  if (!folder) return folder.error();
  out->folder_ = std::move(*folder);
  const std::filesystem::path& staging = out->folder_->path();
  if (request.write_trace) {
    out->trace_ = io::MakeTraceOutput(staging, world, reports_slip);
    if (out->trace_ && !out->trace_->ok()) {
      return core::Internal("cannot write into " + staging.string() + ": " + std::strerror(errno));
    }
  }
  return out;
}

std::vector<model::TickObserver*> RunFolder::observers() const {
  std::vector<model::TickObserver*> out;
  if (trace_) out.push_back(trace_.get());
  for (model::TickObserver* o : request_.extra_observers) out.push_back(o);
  return out;
}

core::Result<model::RunSummary> RunFolder::Close(core::Result<model::RunSummary> summary,
                                                 const model::RunSummary& stopped) {
  const std::filesystem::path& staging = folder_->path();
  if (!summary && stopped.stop) {
    // an anomaly stops the run: the outputs up to the stop are written, then the failure told
    if (trace_) {
      if (auto s = trace_->Commit(); !s) return s.error();
    }
    if (auto s = io::WriteRunFolder(staging, stopped, world_); !s) return s.error();
    if (auto s = folder_->Commit(); !s) return s.error();
    core::Diagnostic d = summary.error();
    PrintWarnings(stopped.warnings);
    d.message += " (outputs up to the stop are in " + request_.out_dir.string() + ")";
    return d;
  }
  if (!summary) return summary;
  // a failed write (a full disk) leaves the run folder as it was: say so, with the folder's name
  const auto left_as_it_was = [&](core::Diagnostic d) {
    d.message += " (" + request_.out_dir.string() + " is left as it was)";
    return d;
  };
  if (trace_) {
    if (auto s = trace_->Commit(); !s) return left_as_it_was(s.error());
  }
  if (auto s = io::WriteRunFolder(staging, *summary, world_); !s) {
    return left_as_it_was(s.error());
  }
  if (request_.write_profile) {
    if (auto s =
            core::WriteFileAtomically(io::In(staging, io::kProfileFile), io::ProfileJson(*summary));
        !s) {
      return left_as_it_was(s.error());
    }
  }
  if (request_.stop != nullptr && request_.stop->load()) {
    return core::Internal("interrupted; no output was written");
  }
  if (auto s = folder_->Commit(); !s) return s.error();
  return summary;
}

core::Result<model::RunSummary> RunWorld(const model::World& world, const RunRequest& request) {
  std::unique_ptr<engine::Engine> own_engine;
  std::unique_ptr<control::Controller> own_controller;
  auto engine = EngineFor(world, request.engine, request.engine_options, &own_engine);
  if (!engine) return engine.error();
  auto controller = ControllerFor(world, request.controller, &own_controller);
  if (!controller) return controller.error();
  auto folder = RunFolder::Open(world, request, (*engine)->reports_slip());
  if (!folder) return folder.error();

  sim::SimOptions options;
  options.observers = (*folder)->observers();
  Progress progress(
      "[" + world.spec.name + " " + (*controller)->name() + " " + (*engine)->name() + "]",
      request.quiet);
  options.progress = [&](double f) { progress.Update(f); };
  options.stop = request.stop;
  options.poll_stop = request.poll_stop;
  model::RunSummary stopped;
  options.stopped_summary = &stopped;
  auto summary = sim::Simulate(world, **engine, **controller, options);
  progress.Done();
  return (*folder)->Close(std::move(summary), stopped);
}

}  // namespace tocsim::run

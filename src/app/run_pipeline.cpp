#include "app/run_pipeline.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "app/progress.h"
#include "core/staged_folder.h"
#include "factory/factory.h"
#include "io/run_folder.h"
#include "io/trace_writer.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace tocsim::app {

namespace {

// the shortest text that reads back as the same double, so world.yaml shows 0.1, not 0.1000...01
std::string ShortestText(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

// a spelled flag: errors about its key name the flag, as they did before --set existed
model::WorldOverride Spelled(const char* flag, const char* key, std::string value) {
  model::WorldOverride o;
  o.key = key;
  o.value = std::move(value);
  o.origin_key = flag;
  return o;
}

}  // namespace

core::Result<model::WorldOverrides> ToWorldOverrides(const RunOverrides& r) {
  model::WorldOverrides out;
  if (r.law) {
    // a law given on the command line replaces a plugin named in the file
    model::WorldOverride drop = Spelled("--law", "controller.plugin", "");
    drop.erase = true;
    out.push_back(drop);
    out.push_back(Spelled("--law", "controller.law", *r.law));
  }
  if (r.gain) out.push_back(Spelled("--gain", "controller.gain", *r.gain));
  if (r.alpha_max) out.push_back(Spelled("--alpha-max", "controller.alpha_max", *r.alpha_max));
  if (r.engine) out.push_back(Spelled("--engine", "engine", *r.engine));
  if (r.duration_s) out.push_back(Spelled("--duration", "duration", ShortestText(*r.duration_s)));
  if (r.dt_s) out.push_back(Spelled("--dt", "dt", ShortestText(*r.dt_s)));
  if (r.seed) out.push_back(Spelled("--seed", "noise.seed", std::to_string(*r.seed)));
  if (r.log_every) out.push_back(Spelled("--log-every", "log_every", std::to_string(*r.log_every)));
  if (r.wheel_inertia) {
    out.push_back(
        Spelled("--wheel-inertia", "model.wheel_inertia", *r.wheel_inertia ? "true" : "false"));
  }
  for (const std::string& kv : r.set) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      return core::BadInput(
          "--set " + kv, 0, "",
          "expected KEY=VALUE, such as --set tau_max=0.1 or --set 'graph.pinned=[0, 2]'");
    }
    out.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return out;
}

core::Result<model::World> LoadWorldWithOverrides(const std::string& path, const RunOverrides& o) {
  auto patches = ToWorldOverrides(o);
  if (!patches) return patches.error();
  return io::LoadWorld(path, *patches);
}

void AddSetOption(CLI::App* cmd, std::vector<std::string>* set) {
  cmd->add_option(
         "--set", *set,
         "Override a world key before the world is checked: KEY=VALUE, KEY a dotted path "
         "(tau_max, graph.topology, robots[2].x), VALUE read as YAML ('graph.pinned=[0, 2]'); "
         "repeatable, applied in order after the other flags")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_exit_when_idle{false};

std::filesystem::path DefaultOutDir(const model::World& world) {
  return std::filesystem::path("runs") / world.spec.name;
}

int Report(const core::Diagnostic& d) {
  std::fprintf(stderr, "%s\n", d.ToString().c_str());
  return d.exit_code();
}

namespace {

// the caller's engine, or the world's (owned by *own)
core::Result<engine::Engine*> EngineFor(const model::World& world, engine::Engine* given,
                                        const engine::EngineOptions& options,
                                        std::unique_ptr<engine::Engine>* own) {
  if (given != nullptr) return given;
  auto made = sim::MakeEngine(world, world.spec.engine, options);
  if (!made) return made.error();
  *own = std::move(*made);
  return own->get();
}

// the caller's controller, or the world's law (owned by *own)
core::Result<control::Controller*> ControllerFor(const model::World& world,
                                                 control::Controller* given,
                                                 std::unique_ptr<control::Controller>* own) {
  if (given != nullptr) return given;
  auto made = sim::MakeController(world);
  if (!made) return made.error();
  *own = std::move(*made);
  return own->get();
}

}  // namespace

core::Result<model::RunSummary> RunWorld(const model::World& world, const RunRequest& request) {
  std::unique_ptr<engine::Engine> own_engine;
  std::unique_ptr<control::Controller> own_controller;
  auto engine = EngineFor(world, request.engine, request.engine_options, &own_engine);
  if (!engine) return engine.error();
  auto controller = ControllerFor(world, request.controller, &own_controller);
  if (!controller) return controller.error();

  // the whole folder is written beside the final one and swapped in at the end
  // (core/staged_folder.h)
  auto folder = core::StagedFolder::Open(request.out_dir, io::RunOwnedFiles());
  if (!folder) return folder.error();
  const std::filesystem::path& staging = (*folder)->path();
  std::unique_ptr<io::TraceWriter> trace;
  sim::SimOptions options;
  if (request.write_trace) {
    trace = std::make_unique<io::TraceWriter>(io::In(staging, io::kTraceFile), world.spec.log_every,
                                              world.spec.tick_count(), (*engine)->reports_slip(),
                                              world.spec.formation.enabled);
    if (!trace->ok()) {
      return core::Internal("cannot write into " + staging.string() + ": " + std::strerror(errno));
    }
    options.observers.push_back(trace.get());
  }
  for (model::TickObserver* o : request.extra_observers) options.observers.push_back(o);
  Progress progress(
      "[" + world.spec.name + " " + (*controller)->name() + " " + (*engine)->name() + "]",
      request.quiet);
  options.progress = [&](double f) { progress.Update(f); };
  options.stop = &g_interrupted;

  model::RunSummary stopped;
  options.stopped_summary = &stopped;
  auto summary = sim::Simulate(world, **engine, **controller, options);
  progress.Done();
  if (!summary && stopped.stop) {
    // an anomaly stops the run: the outputs up to the stop are written, then the failure told
    if (trace) {
      if (auto s = trace->Commit(); !s) return s.error();
    }
    if (auto s = io::WriteRunFolder(staging, stopped, world); !s) return s.error();
    if (auto s = (*folder)->Commit(); !s) return s.error();
    core::Diagnostic d = summary.error();
    PrintWarnings(stopped.warnings);
    d.message += " (outputs up to the stop are in " + request.out_dir.string() + ")";
    return d;
  }
  if (!summary) return summary;
  // a failed write (a full disk) leaves the run folder as it was: say so, with the folder's name
  const auto left_as_it_was = [&](core::Diagnostic d) {
    d.message += " (" + request.out_dir.string() + " is left as it was)";
    return d;
  };
  if (trace) {
    if (auto s = trace->Commit(); !s) return left_as_it_was(s.error());
  }
  if (auto s = io::WriteRunFolder(staging, *summary, world); !s) {
    return left_as_it_was(s.error());
  }
  if (request.write_profile) {
    if (auto s =
            core::WriteFileAtomically(io::In(staging, io::kProfileFile), io::ProfileJson(*summary));
        !s) {
      return left_as_it_was(s.error());
    }
  }
  if (g_interrupted.load()) return core::Internal("interrupted; no output was written");
  if (auto s = (*folder)->Commit(); !s) return s.error();
  return summary;
}

}  // namespace tocsim::app

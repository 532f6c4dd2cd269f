#include "app/run_pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "app/progress.h"
#include "control/controller.h"
#include "io/trace_writer.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace tocsim::app {

core::Result<model::World> LoadWorldWithOverrides(const std::string& path,
                                                  const RunOverrides& o) {
  auto world = io::LoadWorld(path);
  if (!world) return world;
  model::WorldSpec& s = world->spec;
  if (o.law) {
    const auto laws = control::BuiltinLaws();
    if (std::find(laws.begin(), laws.end(), *o.law) == laws.end()) {
      return core::BadInput("", 0, "--law",
                            "unknown law '" + *o.law + "'; built-in laws: consensus, timeopt, "
                            "timeopt-local");
    }
    s.controller.law = *o.law;
    s.controller.plugin_path.clear();
    s.law_line = 0;
  }
  if (o.gain) {
    if (*o.gain == "auto") {
      s.controller.gain_auto = true;
    } else {
      char* end = nullptr;
      const double k = std::strtod(o.gain->c_str(), &end);
      if (end == o.gain->c_str() || *end != '\0' || !(k > 0.0)) {
        return core::BadInput("", 0, "--gain", "expected a positive number or 'auto', got '" + *o.gain + "'");
      }
      s.controller.gain_auto = false;
      s.controller.gain = k;
    }
  }
  if (o.alpha_max) {
    model::ControllerSpec& c = s.controller;
    if (*o.alpha_max == "auto") {
      c.alpha_max_mode = model::ControllerSpec::AlphaMax::kAuto;
    } else if (*o.alpha_max == "inf") {
      c.alpha_max_mode = model::ControllerSpec::AlphaMax::kInf;
    } else {
      char* end = nullptr;
      const double a = std::strtod(o.alpha_max->c_str(), &end);
      if (end == o.alpha_max->c_str() || *end != '\0' || !(a > 0.0) || !std::isfinite(a)) {
        return core::BadInput("", 0, "--alpha-max",
                              "expected auto, inf or a positive number, got '" + *o.alpha_max + "'");
      }
      c.alpha_max_mode = model::ControllerSpec::AlphaMax::kValue;
      c.alpha_max_value = a;
    }
  }
  if (o.engine) {
    if (*o.engine != "ideal" && *o.engine != "bullet") {
      return core::BadInput("", 0, "--engine", "unknown engine '" + *o.engine + "'; engines: ideal, bullet");
    }
    s.engine = *o.engine;
  }
  if (o.duration_s) s.duration_s = *o.duration_s;
  if (o.dt_s) s.dt_s = *o.dt_s;
  if (o.seed) s.noise.seed = *o.seed;
  if (o.log_every) {
    if (*o.log_every < 1) return core::BadInput("", 0, "--log-every", "must be at least 1");
    s.log_every = *o.log_every;
  }
  if (o.wheel_inertia) {
    s.wheel_inertia = *o.wheel_inertia;
    world->params.wheel_inertia = *o.wheel_inertia;
  }
  if (o.duration_s || o.dt_s) {
    if (auto st = io::CheckTiming(s, o.dt_s ? "--dt" : "--duration"); !st) return st.error();
  }
  return world;
}

std::atomic<bool> g_interrupted{false};

std::filesystem::path DefaultOutDir(const model::World& world) {
  return std::filesystem::path("runs") / world.spec.name;
}

int Report(const core::Diagnostic& d) {
  std::fprintf(stderr, "%s\n", d.ToString().c_str());
  return d.exit_code();
}

core::Result<model::RunSummary> RunWorld(const model::World& world, const RunRequest& request) {
  auto engine = sim::MakeEngine(world, world.spec.engine);
  if (!engine) return engine.error();
  auto controller = sim::MakeController(world);
  if (!controller) return controller.error();

  std::error_code ec;
  std::filesystem::create_directories(request.out_dir, ec);
  if (ec) {
    return core::Internal("cannot create the output folder " + request.out_dir.string() + ": " +
                          ec.message());
  }
  // a failed run must not leave an older run's summary looking current
  std::filesystem::remove(request.out_dir / "summary.json", ec);
  std::unique_ptr<io::TraceWriter> trace;
  sim::SimOptions options;
  if (request.write_trace) {
    trace = std::make_unique<io::TraceWriter>(request.out_dir / "trace.csv", world.spec.log_every,
                                              world.spec.tick_count(),
                                              (*engine)->reports_slip());
    if (!trace->ok()) {
      return core::Internal("cannot write into " + request.out_dir.string());
    }
    options.observers.push_back(trace.get());
  }
  for (model::TickObserver* o : request.extra_observers) options.observers.push_back(o);
  Progress progress("[" + world.spec.name + " " + (*controller)->name() + " " +
                        (*engine)->name() + "]",
                    request.quiet);
  options.progress = [&](double f) { progress.Update(f); };
  options.stop = &g_interrupted;

  auto summary = sim::Simulate(world, **engine, **controller, options);
  progress.Done();
  if (!summary) return summary;
  if (trace) {
    if (auto s = trace->Commit(); !s) return s.error();
  }
  if (auto s = io::WriteRunFolder(request.out_dir, *summary, world); !s) return s.error();
  return summary;
}

}  // namespace tocsim::app

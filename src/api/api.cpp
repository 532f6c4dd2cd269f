#include <algorithm>
#include <cstdio>
#include <fstream>
#include <thread>

#include "api/api_internal.h"
#include "api/function_controller.h"
#include "api/trace_recorder.h"
#include "core/worker_pool.h"
#include "factory/factory.h"
#include "io/run_folder.h"
#include "io/trace_reader.h"
#include "io/world_reader.h"
#include "run/run_world.h"
#include "sim/simulation.h"

namespace tocsim {

std::string Version() { return TOCSIM_VERSION; }

Error::Error(Kind kind, std::string file, int line, std::string key, const std::string& what)
    : std::runtime_error(what),
      kind_(kind),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

const std::vector<double>& Trace::column(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (names[c] == name) return columns[c];
  }
  throw Error(Error::Kind::kBadInput, "", 0, name, "the trace has no column '" + name + "'");
}

World World::Load(const std::filesystem::path& path, const Settings& settings) {
  model::WorldOverrides overrides;
  for (const auto& [key, value] : settings) {
    // an error about a setting names the world file (line 0) and the key
    overrides.emplace_back(key, value);
    overrides.back().origin = path.string();
  }
  auto world = io::LoadWorld(path.string(), overrides);
  if (!world) throw api::ToError(world.error());
  return World(std::make_shared<const Impl>(Impl{std::move(*world)}));
}

World World::FromText(const std::string& yaml_text, const std::filesystem::path& path,
                      const Settings& settings) {
  model::WorldOverrides overrides;
  for (const auto& [key, value] : settings) {
    overrides.emplace_back(key, value);
    overrides.back().origin = path.string();
  }
  auto world = io::LoadWorldFromText(yaml_text, path.string(), overrides);
  if (!world) throw api::ToError(world.error());
  return World(std::make_shared<const Impl>(Impl{std::move(*world)}));
}

std::string World::source_text() const { return impl_->world.spec.source_text; }

std::string World::name() const { return impl_->world.spec.name; }
std::string World::file() const { return impl_->world.spec.file; }
int World::n_robots() const { return impl_->world.n_robots(); }
double World::tau_max_Nm() const { return impl_->world.spec.tau_max_Nm; }
double World::dt_s() const { return impl_->world.spec.dt_s; }
double World::duration_s() const { return impl_->world.spec.duration_s; }
std::int64_t World::ticks() const { return impl_->world.spec.tick_count(); }
int World::log_every() const { return impl_->world.spec.log_every; }
std::string World::engine() const { return impl_->world.spec.engine; }
double World::tol() const { return impl_->world.spec.tol; }

std::string World::law() const { return impl_->world.spec.controller.label(); }

namespace {
RobotParams Params(const model::DiffDriveParams& p, bool wheel_inertia) {
  return {p.m_kg, p.J_kgm2, p.r_m, p.b_m, p.c1(wheel_inertia), p.c2(), p.Iw_kgm2};
}

void CheckRobot(const model::World& w, int robot) {
  if (robot < 0 || robot >= w.n_robots()) {
    throw Error(Error::Kind::kBadInput, "", 0, "robot",
                "robot " + std::to_string(robot) + " is not one of the " +
                    std::to_string(w.n_robots()) + " robots");
  }
}
}  // namespace

RobotParams World::params() const {
  return Params(impl_->world.params, impl_->world.spec.wheel_inertia);
}

RobotParams World::params(int robot) const {
  CheckRobot(impl_->world, robot);
  return Params(impl_->world.ParamsOf(robot), impl_->world.spec.wheel_inertia);
}

double World::tau_max_Nm(int robot) const {
  CheckRobot(impl_->world, robot);
  return impl_->world.TauMaxOf(robot);
}

std::vector<std::pair<int, int>> World::edges() const { return impl_->world.graph.edges(); }

std::vector<int> World::pinned() const { return impl_->world.graph.pinned_list(); }

std::array<double, 2> World::reference(double t_s) const {
  const Eigen::Vector2d q_r = impl_->world.ReferenceWheelSpeeds(t_s);
  return {q_r[0], q_r[1]};
}

namespace {

// the run's controller: the caller's function, or the world's law
core::Result<std::unique_ptr<control::Controller>> MakeRunController(const model::World& world,
                                                                     const RunOptions& o) {
  if (!o.controller) return factory::MakeController(world);
  return std::unique_ptr<control::Controller>(std::make_unique<api::FunctionController>(
      o.controller, o.controller_name, world.n_robots(), world.spec.dt_s));
}

// after a failed run: the caller's own exception if its function threw, Interrupt if the
// caller's interrupt stopped it, else the diagnostic
[[noreturn]] void ThrowRunFailure(const core::Diagnostic& d, const control::Controller& c,
                                  bool interrupted) {
  if (const auto* f = dynamic_cast<const api::FunctionController*>(&c); f && f->thrown()) {
    std::rethrow_exception(f->thrown());
  }
  if (interrupted) throw Interrupt();
  throw api::ToError(d);
}

// Run() with the engine's threads chosen (RunMany keeps each run on one core)
RunResult RunOn(const World& w, const RunOptions& options,
                const engine::EngineOptions& engine_options) {
  const model::World world = api::WithLawAndEngine(w.impl().world, options.law, options.engine);
  auto engine = factory::MakeEngine(world, world.spec.engine, engine_options);
  if (!engine) throw api::ToError(engine.error());
  auto controller = MakeRunController(world, options);
  if (!controller) throw api::ToError(controller.error());
  api::TraceRecorder recorder(world.n_robots(), world.spec.log_every, world.spec.tick_count(),
                              (*engine)->reports_slip(), world.spec.formation.enabled);

  bool interrupted = false;
  std::function<bool()> poll;
  if (options.interrupt) {
    poll = [&] { return interrupted = interrupted || options.interrupt(); };
  }
  core::Result<model::RunSummary> summary = core::Internal("not run");
  if (options.out.empty()) {
    sim::SimOptions sim_options;
    if (options.keep_trace) sim_options.observers.push_back(&recorder);
    sim_options.poll_stop = poll;
    summary = sim::Simulate(world, **engine, **controller, sim_options);
  } else {
    run::RunRequest request;
    request.out_dir = options.out;
    request.quiet = true;
    request.controller = controller->get();
    request.engine = engine->get();
    if (options.keep_trace) request.extra_observers.push_back(&recorder);
    request.poll_stop = poll;
    summary = run::RunWorld(world, request);
  }
  if (!summary) ThrowRunFailure(summary.error(), **controller, interrupted);
  return RunResult{io::SummaryJson(*summary, world), recorder.Take()};
}

}  // namespace

RunResult Run(const World& w, const RunOptions& options) { return RunOn(w, options, {}); }

std::vector<RunResult> RunMany(const std::vector<World>& worlds, const RunOptions& options,
                               int threads) {
  RunOptions one = options;
  one.out.clear();
  one.controller = nullptr;
  const int n = static_cast<int>(worlds.size());
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  core::WorkerPool pool(std::max(1, std::min(n, threads > 0 ? threads : hw)));
  std::vector<RunResult> results(worlds.size());
  std::vector<std::exception_ptr> failures(worlds.size());
  pool.ParallelFor(n, [&](int i) {
    try {
      engine::EngineOptions single;
      single.threads = 1;
      results[i] = RunOn(worlds[i], one, single);
    } catch (...) {
      failures[i] = std::current_exception();
    }
  });
  for (const std::exception_ptr& f : failures) {
    if (f) std::rethrow_exception(f);
  }
  return results;
}

RunResult ReadRun(const std::filesystem::path& dir) {
  auto summary = io::Summary::Read(dir);
  if (!summary) throw api::ToError(summary.error());
  auto table = io::ReadTrace(io::TraceIn(dir));
  if (!table) throw api::ToError(table.error());

  // rows are (tick, robot) in robot order; the robot column says how many robots there are
  const std::vector<double>& robot = table->column("robot");
  int n = 0;
  while (n < static_cast<int>(robot.size()) && robot[n] == n) ++n;
  if (n == 0 || table->rows() % static_cast<std::size_t>(n) != 0) {
    throw Error(Error::Kind::kBadInput, table->file(), 0, "robot",
                table->file() + ": error: robot: rows are not one per robot per sample");
  }
  RunResult result{summary->text(), Trace{}};
  result.trace.names = table->names();
  for (const std::string& name : table->names())
    result.trace.columns.push_back(table->column(name));
  result.trace.rows = static_cast<std::int64_t>(table->rows()) / n;
  result.trace.n_robots = n;
  for (std::size_t row = 0; row < robot.size(); ++row) {
    if (robot[row] != static_cast<double>(row % n)) {
      throw Error(Error::Kind::kBadInput, table->file(), table->line_of_row(row), "robot",
                  table->file() + ":" + std::to_string(table->line_of_row(row)) +
                      ": error: robot: expected robot " + std::to_string(row % n));
    }
  }
  return result;
}

}  // namespace tocsim

namespace tocsim::api {

Error ToError(const core::Diagnostic& d) {
  return Error(
      d.kind == core::ErrorKind::kBadInput ? Error::Kind::kBadInput : Error::Kind::kSimulation,
      d.file, d.line, d.key, d.ToString());
}

model::World WithLawAndEngine(const model::World& world, const std::string& law,
                              const std::string& engine) {
  model::World w = world;
  if (!law.empty()) {
    w.spec.controller.law = law;
    w.spec.controller.plugin_path.clear();
    w.spec.key_lines.erase("controller.law");
  }
  if (!engine.empty()) w.spec.engine = engine;
  return w;
}

}  // namespace tocsim::api

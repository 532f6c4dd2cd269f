// tocsim::Simulation: the caller steps the run. The tick loop stays the one function
// sim::Simulate, run on a worker thread whose controller hands each tick to the caller and waits
// for the torques (HandoverController), so a stepped run and `tocsim run` share every line of
// the loop: noise, clamp, metrics, trace, run folder. Only one side runs at a time.
#include "sim/simulation.h"

#include <thread>

#include "api/api_internal.h"
#include "api/function_controller.h"
#include "api/trace_recorder.h"
#include "app/run_pipeline.h"
#include "factory/factory.h"
#include "io/run_folder.h"

namespace tocsim {

struct Simulation::Impl {
  World world;
  model::World model_world;
  std::unique_ptr<engine::Engine> engine;
  std::unique_ptr<api::HandoverController> controller;
  std::unique_ptr<api::TraceRecorder> recorder;
  std::thread worker;
  // under controller->mutex(): set by the worker when the loop returns
  bool finished = false;
  std::optional<core::Result<model::RunSummary>> outcome;
  // caller side, between steps
  bool done = false;
  std::optional<Error> failed;
  RunResult result;
  mutable std::vector<model::RobotSample> samples;

  Impl(const World& w, const Options& o) : world(w) {
    model_world = api::WithLawAndEngine(world.impl().world, "", o.engine);
    auto made = sim::MakeEngine(model_world, model_world.spec.engine);
    if (!made) throw api::ToError(made.error());
    engine = std::move(*made);
    controller =
        std::make_unique<api::HandoverController>(o.controller_name, model_world.n_robots());
    recorder = std::make_unique<api::TraceRecorder>(
        model_world.n_robots(), model_world.spec.log_every, model_world.spec.tick_count(),
        engine->reports_slip(), model_world.spec.formation.enabled);
    samples.resize(model_world.n_robots());
    worker = std::thread([this, o] { Work(o); });
    std::unique_lock lock(controller->mutex());
    if (!controller->AwaitTick(lock, finished)) Finish(lock);
  }

  // the worker: the whole run, in memory or into the run folder
  void Work(const Options& o) {
    core::Result<model::RunSummary> summary = core::Internal("not run");
    if (o.out.empty()) {
      sim::SimOptions sim_options;
      if (o.keep_trace) sim_options.observers.push_back(recorder.get());
      summary = sim::Simulate(model_world, *engine, *controller, sim_options);
    } else {
      app::RunRequest request;
      request.out_dir = o.out;
      request.quiet = true;
      request.controller = controller.get();
      request.engine = engine.get();
      if (o.keep_trace) request.extra_observers.push_back(recorder.get());
      summary = app::RunWorld(model_world, request);
    }
    std::lock_guard lock(controller->mutex());
    outcome = std::move(summary);
    finished = true;
    controller->cv().notify_all();
  }

  // the loop has returned: keep its result or its error
  void Finish(std::unique_lock<std::mutex>& lock) {
    lock.unlock();
    worker.join();
    done = true;
    if (!*outcome) {
      failed = api::ToError(outcome->error());
      return;
    }
    result = RunResult{io::SummaryJson(**outcome, model_world), recorder->Take()};
  }

  ~Impl() {
    if (worker.joinable()) {
      controller->Cancel();
      worker.join();
    }
  }
};

Simulation::Simulation(const World& world, const Options& options)
    : impl_(std::make_unique<Impl>(world, options)) {
  if (impl_->failed) throw *impl_->failed;
}

Simulation::~Simulation() = default;

const World& Simulation::world() const { return impl_->world; }

std::int64_t Simulation::tick() const {
  return impl_->done ? impl_->model_world.spec.tick_count() + 1 : impl_->controller->tick();
}

double Simulation::t_s() const {
  return impl_->done ? impl_->model_world.spec.duration_s : impl_->controller->t_s();
}

bool Simulation::done() const { return impl_->done; }

std::span<const double> Simulation::wheel_speeds() const { return impl_->controller->q(); }

std::array<double, 5> Simulation::pose(int i) const {
  if (i < 0 || i >= impl_->model_world.n_robots()) {
    throw Error(Error::Kind::kBadInput, "", 0, "robot",
                "robot " + std::to_string(i) + " does not exist (the world has " +
                    std::to_string(impl_->model_world.n_robots()) + " robots)");
  }
  impl_->engine->Sample(impl_->samples);
  const model::RobotSample& s = impl_->samples[i];
  return {s.x_m, s.y_m, s.yaw_rad, s.v_mps, s.omega_radps};
}

double Simulation::error() const {
  impl_->engine->Sample(impl_->samples);
  const Eigen::Vector2d q_r = impl_->model_world.ReferenceWheelSpeeds(t_s());
  double E = 0.0;
  for (const model::RobotSample& s : impl_->samples) {
    E = std::max(E, (s.q - q_r).cwiseAbs().maxCoeff());
  }
  return E;
}

int Simulation::Step(std::span<const double> tau, std::span<const double> alpha) {
  Impl& m = *impl_;
  const auto n = static_cast<std::size_t>(m.model_world.n_robots());
  if (m.failed) throw *m.failed;
  if (m.done) {
    throw Error(Error::Kind::kSimulation, "", 0, "",
                "the run is over (t = " + std::to_string(m.model_world.spec.duration_s) +
                    " s); make a new Simulation");
  }
  if (tau.size() != 2 * n || (!alpha.empty() && alpha.size() != n)) {
    throw Error(Error::Kind::kBadInput, "", 0, "tau",
                "Step: expected " + std::to_string(2 * n) + " torques and " + std::to_string(n) +
                    " gains (or none), got " + std::to_string(tau.size()) + " and " +
                    std::to_string(alpha.size()));
  }
  if (auto bad = api::NonFiniteTorque(tau, tick(), t_s())) {
    throw Error(Error::Kind::kBadInput, "", 0, "tau", *bad);
  }
  const double tau_max = m.model_world.spec.tau_max_Nm;
  int clamped = 0;
  for (double t : tau) clamped += (t > tau_max || t < -tau_max) ? 1 : 0;

  m.controller->Give(tau, alpha);
  std::unique_lock lock(m.controller->mutex());
  if (!m.controller->AwaitTick(lock, m.finished)) {
    m.Finish(lock);
    if (m.failed) throw *m.failed;
  }
  return clamped;
}

const RunResult& Simulation::result() const {
  if (impl_->failed) throw *impl_->failed;
  if (!impl_->done) {
    throw Error(Error::Kind::kSimulation, "", 0, "",
                "the run is not over: step it to the end (tick " + std::to_string(tick()) + " of " +
                    std::to_string(impl_->model_world.spec.tick_count()) + ")");
  }
  return impl_->result;
}

}  // namespace tocsim

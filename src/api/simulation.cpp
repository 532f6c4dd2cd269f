// tocsim::Simulation: the caller steps the run. It drives sim::TickLoop directly on the
// caller's thread, Begin() and Finish() per tick with the caller's torques in between, so a
// stepped run and `tocsim run` share every line of the loop: noise, clamp, metrics, trace, run
// folder (run::RunFolder).
#include "sim/simulation.h"

#include <algorithm>
#include <array>
#include <atomic>

#include "api/api_internal.h"
#include "api/function_controller.h"
#include "api/trace_recorder.h"
#include "factory/factory.h"
#include "io/run_folder.h"
#include "run/run_world.h"

namespace tocsim {

struct Simulation::Impl {
  World world;
  model::World model_world;
  std::unique_ptr<engine::Engine> engine;
  std::unique_ptr<api::GivenController> controller;
  std::unique_ptr<api::TraceRecorder> recorder;
  run::RunRequest request;
  std::unique_ptr<run::RunFolder> folder;  ///< with Options::out: the run folder being written
  sim::SimOptions sim_options;
  model::RunSummary stopped;
  std::unique_ptr<sim::TickLoop> loop;
  std::vector<double> q;           ///< the measured speeds of the tick begun, flat
  std::vector<double> poses;       ///< the true x, y, yaw, v, omega of the tick begun, 5 per robot
  std::vector<double> references;  ///< each robot's q_i* of the tick begun, 2 per robot
  bool done = false;
  std::optional<Error> failed;
  RunResult result;
  mutable std::vector<model::RobotSample> samples;
  std::atomic<bool> stepping{false};  ///< a Step() under way (a second thread is refused)

  Impl(const World& w, const Options& o) : world(w) {
    model_world = api::WithLawAndEngine(world.impl().world, "", o.engine);
    auto made = factory::MakeEngine(model_world, model_world.spec.engine);
    if (!made) throw api::ToError(made.error());
    engine = std::move(*made);
    const int n = model_world.n_robots();
    controller = std::make_unique<api::GivenController>(o.controller_name, n);
    recorder = std::make_unique<api::TraceRecorder>(
        n, model_world.spec.log_every, model_world.spec.tick_count(), engine->reports_slip(),
        model_world.spec.formation.enabled);
    samples.resize(n);
    q.resize(2 * static_cast<std::size_t>(n));
    poses.resize(5 * static_cast<std::size_t>(n));
    references.resize(2 * static_cast<std::size_t>(n));
    if (o.keep_trace) request.extra_observers.push_back(recorder.get());
    if (!o.out.empty()) {
      // as run::RunWorld: the trace writer first, then the recorder; a stop writes the folder
      request.out_dir = o.out;
      request.quiet = true;
      auto opened = run::RunFolder::Open(model_world, request, engine->reports_slip());
      if (!opened) throw api::ToError(opened.error());
      folder = std::move(*opened);
      sim_options.observers = folder->observers();
      sim_options.stopped_summary = &stopped;
    } else {
      sim_options.observers = request.extra_observers;
    }
    loop = std::make_unique<sim::TickLoop>(model_world, *engine, *controller, sim_options);
    Begin();
  }

  // begins the next tick, or ends the run
  void Begin() {
    if (core::Status s = loop->Begin(); !s) return End(s.error());
    const std::span<const Eigen::Vector2d> q_meas = loop->measured_speeds();
    const std::span<const model::RobotSample> state = loop->state();
    for (std::size_t i = 0; i < q_meas.size(); ++i) {
      q[2 * i] = q_meas[i][0];
      q[2 * i + 1] = q_meas[i][1];
      const model::RobotSample& r = state[i];
      std::copy_n(std::array<double, 5>{r.x_m, r.y_m, r.yaw_rad, r.v_mps, r.omega_radps}.begin(), 5,
                  poses.begin() + 5 * static_cast<std::ptrdiff_t>(i));
    }
    const std::span<const Eigen::Vector2d> ref = loop->reference_speeds();
    for (std::size_t i = 0; i < q_meas.size(); ++i) {
      const Eigen::Vector2d& r = model::ReferenceOf(ref, i);
      references[2 * i] = r[0];
      references[2 * i + 1] = r[1];
    }
  }

  // the loop is over: keep its result (writing the run folder) or its error
  void End(core::Result<model::RunSummary> summary) {
    if (folder) summary = folder->Close(std::move(summary), stopped);
    done = true;
    if (!summary) {
      failed = api::ToError(summary.error());
      return;
    }
    result = RunResult{io::SummaryJson(*summary, model_world), recorder->Take()};
  }

  // finishes the begun tick with the given torques, then begins the next
  void Advance() {
    if (core::Status s = loop->Finish(); !s) return End(s.error());
    if (loop->done()) return End(loop->Summarize());
    Begin();
  }
};

Simulation::Simulation(const World& world, const Options& options)
    : impl_(std::make_unique<Impl>(world, options)) {
  if (impl_->failed) throw *impl_->failed;
}

Simulation::~Simulation() = default;

const World& Simulation::world() const { return impl_->world; }

std::int64_t Simulation::tick() const {
  return impl_->done ? impl_->model_world.spec.tick_count() + 1 : impl_->loop->tick();
}

double Simulation::t_s() const {
  return impl_->done ? impl_->model_world.spec.duration_s : impl_->loop->t_s();
}

bool Simulation::done() const { return impl_->done; }

std::span<const double> Simulation::wheel_speeds() const { return impl_->q; }

std::span<const double> Simulation::poses() const { return impl_->poses; }
std::span<const double> Simulation::references() const { return impl_->references; }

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
  // against each robot's reference (q_i* with a formation, else q_r), on the normalised wheel
  // speeds when the wheels differ, as the loop's E (README, "Heterogeneous teams")
  const std::span<const Eigen::Vector2d> ref = impl_->loop->reference_speeds();
  double E = 0.0;
  for (std::size_t i = 0; i < impl_->samples.size(); ++i) {
    const double scale = impl_->model_world.SpeedScaleOf(static_cast<int>(i));
    const Eigen::Vector2d& r = model::ReferenceOf(ref, i);
    E = std::max(E, (scale * impl_->samples[i].q - r).cwiseAbs().maxCoeff());
  }
  return E;
}

int Simulation::Step(std::span<const double> tau, std::span<const double> alpha) {
  Impl& m = *impl_;
  // one thread at a time: a second caller is told, never left to race the loop
  if (m.stepping.exchange(true)) {
    throw Error(Error::Kind::kSimulation, "", 0, "",
                "Step: another thread is stepping this Simulation; step it from one thread");
  }
  struct Release {
    std::atomic<bool>& flag;
    ~Release() { flag.store(false); }
  } release{m.stepping};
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
  int clamped = 0;
  for (std::size_t k = 0; k < tau.size(); ++k) {
    const double tau_max = m.model_world.TauMaxOf(static_cast<int>(k / 2));  // each robot's own
    clamped += (tau[k] > tau_max || tau[k] < -tau_max) ? 1 : 0;
  }

  m.controller->Give(tau, alpha);
  m.Advance();
  if (m.failed) throw *m.failed;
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

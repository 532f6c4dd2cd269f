#include "sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>

#include "control/isolated_plugin.h"
#include "control/plugin_controller.h"
#include "core/check.h"
#include "engine/bullet/bullet_engine.h"
#include "sim/metrics.h"

namespace tocsim::sim {

ResolvedGains ResolveGains(const model::World& world) {
  const model::ControllerSpec& c = world.spec.controller;
  ResolvedGains g;
  g.gain = c.gain_auto ? control::NoOvershootGain(world.graph, world.spec.dt_s) : c.gain;
  switch (c.alpha_max_mode) {
    case model::ControllerSpec::AlphaMax::kAuto:
      // alpha_max = 1 / (dt k max_i H_ii): I - dt alpha k H has no overshoot (ALGORITHM.md 4)
      g.alpha_max = control::NoOvershootGain(world.graph, world.spec.dt_s) / g.gain;
      break;
    case model::ControllerSpec::AlphaMax::kValue:
      g.alpha_max = c.alpha_max_value;
      break;
    case model::ControllerSpec::AlphaMax::kInf:
      g.alpha_max = std::numeric_limits<double>::infinity();
      break;
  }
  if (c.law == "consensus") g.alpha_max = 1.0;
  return g;
}

core::Result<std::unique_ptr<control::Controller>> MakeController(const model::World& world) {
  const ResolvedGains g = ResolveGains(world);
  control::ControlSetup setup;
  setup.graph = &world.graph;
  setup.params = world.params;
  setup.tau_max_Nm = world.spec.tau_max_Nm;
  setup.dt_s = world.spec.dt_s;
  setup.gain = g.gain;
  setup.alpha_max = g.alpha_max;
  setup.speed_std_radps = world.spec.noise.speed_std_radps;
  setup.torque_std_Nm = world.spec.noise.torque_std_Nm;
  const bool plugin = !world.spec.controller.plugin_path.empty();
  const std::string world_dir = std::filesystem::path(world.spec.file).parent_path().string();
  const model::ControllerSpec& cs = world.spec.controller;
  auto c = !plugin ? control::MakeBuiltinController(cs.law, setup)
           : cs.plugin_isolate
               ? control::LoadIsolatedPluginController(cs.plugin_path, world_dir, setup,
                                                       cs.plugin_deadline_s)
               : control::LoadPluginController(cs.plugin_path, world_dir, setup);
  if (!c) {
    core::Diagnostic d = c.error();
    d.file = world.spec.file;
    d.line = plugin ? world.spec.plugin_line : world.spec.law_line;
    return model::Relocate(d, world.spec.overrides);
  }
  return c;
}

core::Result<std::unique_ptr<engine::Engine>> MakeEngine(const model::World& world,
                                                         const std::string& name,
                                                         const engine::EngineOptions& options) {
  if (name == "ideal") return engine::MakeIdealEngine(world, options);
  if (name == "bullet") return engine::MakeBulletEngine(world, options);
  return core::BadInput("", 0, "engine", "unknown engine '" + name + "'; engines: ideal, bullet");
}

double LowerBound(const model::World& world, const Eigen::Matrix2d& C) {
  const Eigen::Vector2d q_r = world.ReferenceWheelSpeeds(0.0);
  double worst = 0.0;
  for (const model::InitialState& s : world.spec.robots) {
    const Eigen::Vector2d q0 = world.params.WheelSpeeds(s.v_mps, s.omega_radps);
    worst = std::max(worst, (C * (q_r - q0)).cwiseAbs().maxCoeff());
  }
  return worst / world.spec.tau_max_Nm;
}

core::Result<model::RunSummary> Simulate(const model::World& world, engine::Engine& engine,
                                         control::Controller& controller,
                                         const SimOptions& options) {
  const model::WorldSpec& spec = world.spec;
  const int n = world.n_robots();
  TOCSIM_CHECK(engine.size() == n);
  const double dt = spec.dt_s;
  const double tau_max = spec.tau_max_Nm;
  const std::int64_t ticks = spec.tick_count();
  const auto wall_start = std::chrono::steady_clock::now();

  std::vector<model::RobotSample> state(n);
  std::vector<Eigen::Vector2d> q_meas(n), q_prev(n), tau(n), tau_applied(n), accel(n);
  std::vector<double> alpha(n);
  // noise: one seeded stream, drawn in a fixed order (robot, then R before L)
  std::mt19937_64 rng(spec.noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double speed_std = spec.noise.speed_std_radps, torque_std = spec.noise.torque_std_Nm;

  Metrics metrics(dt, tau_max, spec.tol);
  model::RunSummary summary;
  summary.lower_bound_s = LowerBound(world, world.params.C());
  const double saturated_level = tau_max * (1.0 - 1e-9);
  double E0 = 0.0, overshoot = 0.0;
  std::vector<Eigen::Vector2d> e0_sign(n);
  std::vector<int> side(2 * n, 0), crossings(2 * n, 0);
  int max_crossings = 0;
  const std::int64_t progress_every = std::max<std::int64_t>(1, ticks / 100);
  // messages: what robots broadcast at tick k is heard at tick k + 1 (ALGORITHM.md section 8)
  const int msg = controller.message_size();
  TOCSIM_CHECK(msg >= 0 && msg <= control::kMaxMessageSize);
  constexpr double kNothing = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> inbox(static_cast<std::size_t>(world.graph.edge_count() * msg), kNothing);
  std::vector<double> outbox(static_cast<std::size_t>(n * msg));
  std::vector<Eigen::Vector2d> tau_prev(n, Eigen::Vector2d::Zero());

  // a run the engine stops ends one tick early: the failing state is sensed and logged last
  std::int64_t end = ticks;
  std::optional<core::Diagnostic> stopped;
  for (std::int64_t k = 0; k <= end; ++k) {
    const double t = static_cast<double>(k) * dt;
    // sense: the true state, and the wheel speeds the controller sees (with noise)
    engine.Sample(state);
    const Eigen::Vector2d q_r = world.ReferenceWheelSpeeds(t);
    const Eigen::Vector2d qdot_r = Eigen::Vector2d::Zero();  // piecewise-constant reference
    for (int i = 0; i < n; ++i) {
      q_meas[i] = state[i].q;
      if (speed_std > 0.0) {
        q_meas[i][0] += speed_std * gauss(rng);
        q_meas[i][1] += speed_std * gauss(rng);
      }
    }

    // a signal before the controller is asked (an isolated plugin would wait for its answer)
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      return core::Internal("interrupted at t = " + std::to_string(t) + " s; no output was written");
    }
    // control, then the loop's clamp to +-tau_max (eq. 14)
    std::fill(outbox.begin(), outbox.end(), kNothing);
    controller.Compute(control::TickInput{t, q_meas, q_r, qdot_r, inbox, outbox}, tau, alpha);
    if (std::optional<std::string> failure = controller.failure()) {
      return core::Internal("the controller '" + controller.name() + "' failed: " + *failure);
    }
    if (msg > 0) control::DeliverMessages(world.graph, msg, outbox, inbox);
    bool saturated = false;
    double max_abs_tau = 0.0;
    for (int i = 0; i < n; ++i) {
      // checked before the clamp, which would turn inf into tau_max
      if (!tau[i].allFinite() || !std::isfinite(alpha[i])) {
        return core::Internal("robot " + std::to_string(i) + ": the controller '" +
                              controller.name() + "' returned a non-finite torque or alpha at tick " +
                              std::to_string(k) + " (t = " + std::to_string(t) + " s)");
      }
      tau[i] = tau[i].cwiseMax(-tau_max).cwiseMin(tau_max);
      const double a = tau[i].cwiseAbs().maxCoeff();
      max_abs_tau = std::max(max_abs_tau, a);
      saturated = saturated || a >= saturated_level;
    }
    if (k < end) summary.max_abs_torque_Nm = std::max(summary.max_abs_torque_Nm, max_abs_tau);
    // chatter: some wheel's torque flips sign between two applied ticks, |tau| >= tau_max / 2 both
    bool reversed = false;
    for (int i = 0; i < n && k > 0 && k < end; ++i) {
      for (int w = 0; w < 2; ++w) {
        reversed = reversed || (tau[i][w] * tau_prev[i][w] < 0.0 &&
                                std::min(std::abs(tau[i][w]), std::abs(tau_prev[i][w])) >=
                                    0.5 * tau_max);
      }
    }
    std::copy(tau.begin(), tau.end(), tau_prev.begin());
    metrics.RecordReversal(reversed);

    // measure on the true speeds: E, the wheel-acceleration error over the last tick, slip
    double E = 0.0, accel_err = 0.0, slip_max = 0.0, slip_sq = 0.0;
    for (int i = 0; i < n; ++i) {
      E = std::max(E, (state[i].q - q_r).cwiseAbs().maxCoeff());
      accel[i] = k == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d((state[i].q - q_prev[i]) / dt);
      accel_err = std::max(accel_err, (accel[i] - qdot_r).cwiseAbs().maxCoeff());
      slip_max = std::max(slip_max, state[i].slip_mps.cwiseAbs().maxCoeff());
      slip_sq += state[i].slip_mps.squaredNorm() / (2.0 * n);
      q_prev[i] = state[i].q;
    }
    if (k == 0) {
      E0 = E;
      for (int i = 0; i < n; ++i) e0_sign[i] = (state[i].q - q_r).cwiseSign();
    }
    // overshoot: how far an error component has crossed to the other side of zero; crossings:
    // how often it swings from one side of the tol band to the other (oscillation)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d e = state[i].q - q_r;
      overshoot = std::max(overshoot, (-e.cwiseProduct(e0_sign[i])).maxCoeff());
      for (int w = 0; w < 2; ++w) {
        const int now = e[w] > spec.tol * E0 ? 1 : (e[w] < -spec.tol * E0 ? -1 : 0);
        if (now != 0 && side[2 * i + w] != 0 && now != side[2 * i + w]) {
          max_crossings = std::max(max_crossings, ++crossings[2 * i + w]);
        }
        if (now != 0) side[2 * i + w] = now;
      }
    }
    metrics.Record(E, saturated, accel_err, slip_max, slip_sq);

    // log: every observer sees every tick
    const model::TickView view{k, t, state, tau, alpha, accel, E, E <= spec.tol * E0};
    for (model::TickObserver* o : options.observers) o->OnTick(view);

    if (k == end) break;
    // actuate and step: the torque (plus disturbance) is held over [t, t + dt)
    for (int i = 0; i < n; ++i) {
      tau_applied[i] = tau[i];
      if (torque_std > 0.0) {
        tau_applied[i][0] += torque_std * gauss(rng);
        tau_applied[i][1] += torque_std * gauss(rng);
      }
    }
    if (core::Status s = engine.Step(tau_applied, dt); !s) {
      core::Diagnostic d = s.error();
      d.message = "at t = " + std::to_string(t + dt) + " s: " + d.message;
      const bool anomaly = engine.rigid_report() && engine.rigid_report()->anomaly;
      if (!anomaly || options.stopped_summary == nullptr) return d;
      stopped = std::move(d);
      end = k + 1;
      continue;
    }
    if (options.progress && k % progress_every == 0) {
      options.progress(static_cast<double>(k) / static_cast<double>(ticks));
    }
  }
  if (options.progress) options.progress(1.0);

  // the summary
  const ResolvedGains g = ResolveGains(world);
  summary.world = spec.name;
  summary.engine = engine.name();
  summary.law = controller.name();
  summary.n_robots = n;
  summary.dt_s = dt;
  summary.duration_s = static_cast<double>(ticks) * dt;
  summary.tau_max_Nm = tau_max;
  summary.m = world.params.m_kg;
  summary.J = world.params.J_kgm2;
  summary.r = world.params.r_m;
  summary.b = world.params.b_m;
  summary.c1 = world.params.c1();
  summary.c2 = world.params.c2();
  summary.Iw = world.params.Iw_kgm2;
  summary.wheel_inertia = world.params.wheel_inertia;
  summary.gain = g.gain;
  summary.alpha_max = g.alpha_max;
  summary.has_noise = speed_std > 0.0 || torque_std > 0.0;
  summary.has_slip = engine.reports_slip();
  metrics.Finish(&summary);
  summary.overshoot_rel = E0 > 0.0 ? overshoot / E0 : 0.0;
  summary.max_crossings = max_crossings;
  summary.max_hops = world.graph.max_hops();
  summary.relay_bound_s = summary.lower_bound_s + summary.max_hops * dt;
  if (const model::RigidReport* rigid = engine.rigid_report()) summary.rigid = *rigid;
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (stopped) {
    *options.stopped_summary = std::move(summary);
    return *stopped;
  }
  return summary;
}

}  // namespace tocsim::sim

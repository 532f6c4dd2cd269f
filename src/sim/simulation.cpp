#include "sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "control/law_table.h"
#include "core/check.h"
#include "core/worker_pool.h"
#include "sim/metrics.h"
#include "sim/warnings.h"

namespace tocsim::sim {

std::shared_ptr<const control::Formation> ResolveRunFormation(const model::World& world) {
  if (!world.spec.formation.enabled) return nullptr;
  // the inner law's rate: k for the baseline (alpha = 1: a pinned robot's own error dies out at
  // k), k alpha_max for the time-optimal laws, at most 1 / dt (relay and plugins: deadbeat as far
  // as the tracker can tell). With the feedforward unscaled the cascade is robust beyond it
  // (README, formations), so this bound is a margin, not a stability limit.
  const double rate = control::InnerRateOf(world, control::ResolveGains(world));
  return std::make_shared<const control::Formation>(control::ResolveFormation(world, rate));
}

double RobotLowerBound(const model::World& world, int i, bool wheel_inertia) {
  const model::DiffDriveParams& p = world.ParamsOf(i);
  const model::ReferenceSegment& ref = world.spec.ReferenceAt(0.0);
  const model::InitialState& s = world.spec.robots[static_cast<std::size_t>(i)];
  const Eigen::Vector2d q_r = p.WheelSpeeds(ref.v_mps, ref.omega_radps);
  const Eigen::Vector2d q0 = p.WheelSpeeds(s.v_mps, s.omega_radps);
  return (p.C(wheel_inertia) * (q_r - q0)).cwiseAbs().maxCoeff() / world.TauMaxOf(i);
}

double LowerBound(const model::World& world, bool wheel_inertia) {
  if (!world.heterogeneous()) {
    // the team's C and tau_max: the largest torque over robots, divided once
    const Eigen::Matrix2d C = world.params.C(wheel_inertia);
    const Eigen::Vector2d q_r = world.ReferenceWheelSpeeds(0.0);
    double worst = 0.0;
    for (const model::InitialState& s : world.spec.robots) {
      const Eigen::Vector2d q0 = world.params.WheelSpeeds(s.v_mps, s.omega_radps);
      worst = std::max(worst, (C * (q_r - q0)).cwiseAbs().maxCoeff());
    }
    return worst / world.spec.tau_max_Nm;
  }
  double worst = 0.0;
  for (int i = 0; i < world.n_robots(); ++i) {
    worst = std::max(worst, RobotLowerBound(world, i, wheel_inertia));
  }
  return worst;
}

double InformationBound(const model::World& world, bool wheel_inertia) {
  const std::vector<int> hops = world.graph.HopsFromPinned();
  // identical robots: the team's C and q_r once (a million robots are a pass over their starts)
  const Eigen::Matrix2d C = world.params.C(wheel_inertia);
  const Eigen::Vector2d q_r = world.ReferenceWheelSpeeds(0.0);
  double worst = 0.0;
  for (int i = 0; i < world.n_robots(); ++i) {
    double t_star = 0.0;
    if (world.heterogeneous()) {
      t_star = RobotLowerBound(world, i, wheel_inertia);
    } else {
      const model::InitialState& s = world.spec.robots[static_cast<std::size_t>(i)];
      const Eigen::Vector2d q0 = world.params.WheelSpeeds(s.v_mps, s.omega_radps);
      t_star = (C * (q_r - q0)).cwiseAbs().maxCoeff() / world.spec.tau_max_Nm;
    }
    worst = std::max(worst, hops[static_cast<std::size_t>(i)] * world.spec.dt_s + t_star);
  }
  return worst;
}

namespace {

using Clock = std::chrono::steady_clock;

/// Adds the wall time from its construction to its destruction to `*total_s` (PhaseProfile).
class PhaseTimer {
 public:
  explicit PhaseTimer(double* total_s) : total_s_(total_s), start_(Clock::now()) {}
  ~PhaseTimer() { *total_s_ += std::chrono::duration<double>(Clock::now() - start_).count(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double* total_s_;
  Clock::time_point start_;
};

constexpr double kNothing = std::numeric_limits<double>::quiet_NaN();

/// The loop's per-robot phases (sense, clamp, measure) run over blocks of robots, on the engine's
/// threads when it has them. The blocks' results are maxima and flags, combined in block order,
/// so they do not depend on the thread count; the one sum (slip's mean square) runs in robot
/// order after them, so every result has the bits of one serial pass.
constexpr int kLoopBlock = core::kRobotBlock;

/// One block's share of the clamp phase.
struct ClampBlock {
  int first_bad = -1;  ///< the block's first robot with a non-finite torque or alpha
  double max_abs_tau = 0.0;
  bool saturated = false, reversed = false;
};

/// One block's share of the measure phase.
struct MeasureBlock {
  double E = 0.0, accel_err = 0.0, slip_max = 0.0;
  double F_sq = 0.0, heading = 0.0;  // formation
  Metrics::WheelErrors wheel;
};

// a stop that is not physics: the controller failed, or returned what nothing may use
model::Anomaly ControllerStop(std::string detail, int robot, std::int64_t tick, double t_s) {
  model::Anomaly a;
  a.kind = model::AnomalyKind::kController;
  a.robot = robot;
  a.tick = tick;
  a.t_s = t_s;
  a.pitch_deg = a.roll_deg = a.z_m = std::numeric_limits<double>::quiet_NaN();
  a.detail = std::move(detail);
  return a;
}

// an engine that failed without a report of its own (the ideal model's NaN): the first robot
// whose state is no longer finite
model::Anomaly StateStop(const engine::Engine& engine, std::string detail, std::int64_t tick,
                         double t_s) {
  std::vector<model::RobotSample> after(static_cast<std::size_t>(engine.size()));
  engine.Sample(after);
  model::Anomaly a = ControllerStop(std::move(detail), -1, tick, t_s);
  a.kind = model::AnomalyKind::kNan;
  for (std::size_t i = 0; i < after.size() && a.robot < 0; ++i) {
    const model::RobotSample& r = after[i];
    if (!std::isfinite(r.x_m + r.y_m + r.yaw_rad + r.q[0] + r.q[1])) a.robot = static_cast<int>(i);
  }
  return a;
}

}  // namespace

/// The tick loop: what one tick hands the next, and its phases in the order they run.
class TickLoop::Impl {
 public:
  Impl(const model::World& world, engine::Engine& engine, control::Controller& controller,
       const SimOptions& options)
      : wall_start_(Clock::now()),
        world_(world),
        spec_(world.spec),
        engine_(engine),
        controller_(controller),
        options_(options),
        n_(world.n_robots()),
        dt_(world.spec.dt_s),
        tau_max_(world.spec.tau_max_Nm),
        robot_tau_max_(model::PerRobotOf(world, [&](int i) { return world.TauMaxOf(i); })),
        speed_scale_(model::PerRobotOf(world, [&](int i) { return world.SpeedScaleOf(i); })),
        normalise_(world.wheel_radii_differ()),
        msg_(controller.message_size()),
        // noise: one seeded stream, drawn in a fixed order (robot, then R before L)
        rng_(world.spec.noise.seed),
        state_(n_),
        q_meas_(n_),
        q_prev_(n_),
        tau_(n_),
        tau_applied_(n_),
        accel_(n_),
        tau_prev_(n_, Eigen::Vector2d::Zero()),
        pitch_rate_meas_(n_, 0.0),
        alpha_(n_),
        // messages: what robots broadcast at tick k is heard at tick k + 1 (ALGORITHM.md 8)
        inbox_(static_cast<std::size_t>(world.graph.edge_count() * msg_), kNothing),
        outbox_(static_cast<std::size_t>(n_ * msg_)),
        metrics_(dt_, tau_max_, world.spec.tol),
        pose_meas_(n_),
        formation_(ResolveRunFormation(world)) {
    if (formation_) {
      leader_ = world.spec.formation.origin;
      slots_.resize(n_);
      motions_.resize(n_);
      slot_poses_.resize(n_);
      q_ref_.resize(n_);
      q_ref_prev_.resize(n_);
      qdot_ref_.assign(n_, Eigen::Vector2d::Zero());
    }
    TOCSIM_CHECK(engine.size() == n_);
    clamp_blocks_.resize(static_cast<std::size_t>(Blocks()));
    measure_blocks_.resize(static_cast<std::size_t>(Blocks()));
    TOCSIM_CHECK(msg_ >= 0 && msg_ <= control::kMaxMessageSize);
    ticks_ = spec_.tick_count();
    end_ = ticks_;
    progress_every_ = std::max<std::int64_t>(1, ticks_ / 100);
  }

  core::Status Begin();
  core::Status Finish();
  core::Result<model::RunSummary> Summarize();

  // the tick being stepped, and the loop's end: a run the engine stops ends one tick early
  std::int64_t k_ = 0, ticks_ = 0, end_ = 0, progress_every_ = 1;
  bool begun_ = false, done_ = false;
  std::optional<core::Diagnostic> stopped_;  ///< a stop that still gives a summary

  int Blocks() const { return (n_ + kLoopBlock - 1) / kLoopBlock; }
  // fn(block, begin, end) for each block of robots, on the engine's threads when it has them
  template <typename Fn>
  void ForEachBlock(const Fn& fn) {
    core::ForEachBlock(pool_, n_, kLoopBlock, fn);
  }

  void Sense();
  void Plan(std::int64_t k, double t);
  core::Status Control(std::int64_t k, double t);
  core::Status Clamp(std::int64_t k, std::int64_t end, double t);
  void Measure(std::int64_t k);
  void MeasureBlockOf(std::int64_t k, int begin, int end, bool wheel, MeasureBlock* out);
  void Log(std::int64_t k, double t);
  core::Status ActuateAndStep(double t);
  model::RunSummary Summary();

  const Clock::time_point wall_start_;  // the summary's wall_time_s counts from here
  const model::World& world_;
  const model::WorldSpec& spec_;
  engine::Engine& engine_;
  core::WorkerPool* pool_ = engine_.workers();  // the engine's threads, between its calls
  control::Controller& controller_;
  // what Sense measures besides the speeds: the poses for the law or the formation's tracker, the
  // gyros for the law
  const bool reads_pose_ = controller_.reads_pose() || world_.spec.formation.enabled;
  const bool reads_pitch_rate_ = controller_.reads_pitch_rate();
  const SimOptions& options_;
  const int n_;
  const double dt_, tau_max_;
  // a heterogeneous team: each robot's torque limit and the factor r_i / r that normalises its
  // wheel speeds (model::World::SpeedScaleOf), applied when some robot's wheels differ
  const model::PerRobot<double> robot_tau_max_, speed_scale_;
  const bool normalise_;
  std::vector<model::RobotSample> state_normalised_;  // state_ with normalised wheel speeds
  std::vector<Eigen::Vector2d> q_ref_own_;            // q_ref_ in each robot's own wheel speeds
  const int msg_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::vector<model::RobotSample> state_;
  std::vector<Eigen::Vector2d> q_meas_, q_prev_, tau_, tau_applied_, accel_, tau_prev_;
  std::vector<double> pitch_rate_meas_;  // the chassis gyros (rad/s), noiseless
  std::vector<double> alpha_;
  std::vector<double> inbox_, outbox_;
  Metrics metrics_;
  model::PhaseProfile profile_;
  // formation (ALGORITHM.md section 9): measured poses, the virtual leader, each robot's slot and
  // wheel-speed reference (only with a formation; without, q_r is every robot's: RefSpan)
  std::vector<model::Pose2> pose_meas_;
  std::shared_ptr<const control::Formation> formation_;
  model::Pose2 leader_;
  model::LeaderState leader_state_;
  std::vector<model::Slot> slots_;
  std::vector<model::SlotMotion> motions_;  // each slot's motion under the twist in force
  double motion_v_ = 0.0, motion_omega_ = 0.0;
  std::vector<model::Pose2> slot_poses_;
  std::vector<Eigen::Vector2d> q_ref_, q_ref_prev_, qdot_ref_;
  double F_ = 0.0;                      // this tick's formation error (m)
  std::optional<model::Anomaly> stop_;  ///< why the run stopped (summary.stop)
  double max_abs_torque_ = 0.0;         // over the applied ticks (N m)
  double E_ = 0.0, E0_ = 0.0;           // this tick's E and the first tick's (rad/s)
  bool saturated_ = false;              // some motor of this tick at tau_max
  std::vector<ClampBlock> clamp_blocks_;
  std::vector<MeasureBlock> measure_blocks_;
  Eigen::Vector2d q_r_ = Eigen::Vector2d::Zero();  // the tick's q_r, from Begin
  // each robot's reference: q_ref_ with a formation, else q_r_ alone (every robot's)
  std::span<const Eigen::Vector2d> RefSpan() const {
    return formation_ ? std::span<const Eigen::Vector2d>(q_ref_)
                      : std::span<const Eigen::Vector2d>(&q_r_, 1);
  }
  bool wheel_errors_begun_ = false;
};

// sense: the true state, and the wheel speeds the controller sees (with noise)
void TickLoop::Impl::Sense() {
  const PhaseTimer timer(&profile_.sense_s);
  engine_.Sample(state_);
  ForEachBlock([&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) q_meas_[i] = state_[i].q;
    for (int i = begin; i < end && reads_pitch_rate_; ++i) {
      pitch_rate_meas_[i] = state_[i].pitch_rate_radps;
    }
    for (int i = begin; i < end && reads_pose_; ++i) {
      pose_meas_[i] = {state_[i].x_m, state_[i].y_m, state_[i].yaw_rad};
    }
  });
  // the noise: one stream, robot by robot, so serial
  const double speed_std = spec_.noise.speed_std_radps;
  for (int i = 0; i < n_ && speed_std > 0.0; ++i) {
    q_meas_[i][0] += speed_std * gauss_(rng_);
    q_meas_[i][1] += speed_std * gauss_(rng_);
  }
  // wheels of different sizes: the law and E compare the speeds the URDF's wheels would turn at
  if (normalise_) {
    state_normalised_ = state_;
    for (std::size_t i = 0; i < state_.size(); ++i) {
      q_meas_[i] *= speed_scale_[i];
      state_normalised_[i].q *= speed_scale_[i];
    }
  }
  // the pose a law sees: drawn after the speeds, so a world without pose noise keeps its stream
  const double pos_std = spec_.noise.pose_std_m, yaw_std = spec_.noise.pose_std_rad;
  model::Pose2 unread;  // a law that reads no pose: the draws still happen, for the stream's sake
  for (int i = 0; i < n_ && (pos_std > 0.0 || yaw_std > 0.0); ++i) {
    model::Pose2& p = reads_pose_ ? pose_meas_[i] : unread;
    if (pos_std > 0.0) {
      p.x_m += pos_std * gauss_(rng_);
      p.y_m += pos_std * gauss_(rng_);
    }
    if (yaw_std > 0.0) p.yaw_rad += yaw_std * gauss_(rng_);
  }
}

// plan (formation only): each robot's slot on the virtual leader and the tracker's wheel-speed
// reference q_i* from the measured pose, with its rate (ALGORITHM.md section 9)
void TickLoop::Impl::Plan(std::int64_t k, double t) {
  if (!formation_) return;
  const model::ReferenceSegment& ref = spec_.ReferenceAt(t);
  leader_state_ = {leader_, ref.v_mps, ref.omega_radps};
  // how each slot moves changes only with the twist; the leader's heading once per tick
  if (k == 0 || ref.v_mps != motion_v_ || ref.omega_radps != motion_omega_) {
    motion_v_ = ref.v_mps;
    motion_omega_ = ref.omega_radps;
    for (int i = 0; i < n_; ++i) {
      motions_[i] = model::SlotMotionOf(ref.v_mps, ref.omega_radps, formation_->offsets[i]);
    }
  }
  const double c = std::cos(leader_.yaw_rad), s = std::sin(leader_.yaw_rad);
  for (int i = 0; i < n_; ++i) {
    slots_[i] = model::SlotAt(leader_state_, c, s, formation_->offsets[i], motions_[i]);
    slot_poses_[i] = slots_[i].pose;
    q_ref_[i] = control::TrackSlot(*formation_, slots_[i], pose_meas_[i]);
    qdot_ref_[i] =
        k == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d((q_ref_[i] - q_ref_prev_[i]) / dt_);
    q_ref_prev_[i] = q_ref_[i];
  }
}

// control: the law (or plugin) on the measured speeds; its broadcasts go out for the next tick
core::Status TickLoop::Impl::Control(std::int64_t k, double t) {
  const PhaseTimer timer(&profile_.control_s);
  const Eigen::Vector2d& q_r = q_r_;                       // Begin's
  const Eigen::Vector2d qdot_r = Eigen::Vector2d::Zero();  // piecewise-constant reference
  std::fill(outbox_.begin(), outbox_.end(), kNothing);
  control::TickInput in{t, q_meas_, q_r, qdot_r, inbox_, outbox_};
  if (controller_.reads_pose()) in.pose = pose_meas_;
  if (reads_pitch_rate_) in.pitch_rate = pitch_rate_meas_;
  in.workers = pool_;
  if (formation_) {
    in.q_ref = q_ref_;
    in.qdot_ref = qdot_ref_;
    in.leader = &leader_state_;
  }
  controller_.Compute(in, tau_, alpha_);
  if (std::optional<std::string> failure = controller_.failure()) {
    // a signal that cut an isolated plugin's tick short, or a caller who closed the run, is an
    // interrupt, not a stop
    if ((options_.stop != nullptr && options_.stop->load()) || controller_.interrupted()) {
      return core::Internal("interrupted at t = " + std::to_string(t) +
                            " s; no output was written");
    }
    stop_ = ControllerStop(*failure, controller_.failure_robot(), k, t);
    return core::Internal("the controller '" + controller_.name() + "' failed: " + *failure);
  }
  if (msg_ > 0) control::DeliverMessages(world_.graph, msg_, outbox_, inbox_);
  return core::Ok{};
}

// clamp to +-tau_max (eq. 14); saturation, the largest torque and chatter on the clamped torques
core::Status TickLoop::Impl::Clamp(std::int64_t k, std::int64_t end, double t) {
  const PhaseTimer timer(&profile_.clamp_s);
  const bool applied = k > 0 && k < end;  // chatter is counted between two applied ticks
  ForEachBlock([&](int b, int begin, int stop) {
    ClampBlock o;  // a local: the blocks' results share cache lines
    for (int i = begin; i < stop; ++i) {
      // checked before the clamp, which would turn inf into tau_max
      if (!tau_[i].allFinite() || !std::isfinite(alpha_[i])) {
        o.first_bad = i;
        break;
      }
      const double limit = robot_tau_max_[static_cast<std::size_t>(i)];
      tau_[i] = tau_[i].cwiseMax(-limit).cwiseMin(limit);
      const double a = tau_[i].cwiseAbs().maxCoeff();
      o.max_abs_tau = std::max(o.max_abs_tau, a);
      o.saturated = o.saturated || a >= limit * (1.0 - 1e-9);
      // chatter: a wheel's torque flips sign between two applied ticks, |tau| >= tau_max / 2 both
      for (int w = 0; w < 2 && applied; ++w) {
        o.reversed = o.reversed ||
                     (tau_[i][w] * tau_prev_[i][w] < 0.0 &&
                      std::min(std::abs(tau_[i][w]), std::abs(tau_prev_[i][w])) >= 0.5 * limit);
      }
      tau_prev_[i] = tau_[i];
    }
    clamp_blocks_[static_cast<std::size_t>(b)] = o;
  });
  saturated_ = false;
  double max_abs_tau = 0.0;
  bool reversed = false;
  for (const ClampBlock& o : clamp_blocks_) {
    if (o.first_bad >= 0) {
      const int i = o.first_bad;
      const std::string why = "robot " + std::to_string(i) + ": the controller '" +
                              controller_.name() +
                              "' returned a non-finite torque or alpha at tick " +
                              std::to_string(k) + " (t = " + std::to_string(t) + " s)";
      stop_ = ControllerStop(why, i, k, t);
      return core::Internal(why);
    }
    max_abs_tau = std::max(max_abs_tau, o.max_abs_tau);
    saturated_ = saturated_ || o.saturated;
    reversed = reversed || o.reversed;
  }
  if (k < end) max_abs_torque_ = std::max(max_abs_torque_, max_abs_tau);
  metrics_.RecordReversal(reversed);
  return core::Ok{};
}

// measure on the true speeds: E, the wheel-acceleration error over the last tick, slip,
// overshoot and crossings
void TickLoop::Impl::Measure(std::int64_t k) {
  const PhaseTimer timer(&profile_.measure_s);
  // every robot's reference: its own with a formation, else q_r for all (one entry)
  const std::span<const Eigen::Vector2d> ref = RefSpan();
  // the crossings' band is tol E0: on the first tick E0 is this tick's E, so the wheel errors wait
  // for the whole team's E
  const bool wheel_now = wheel_errors_begun_;
  ForEachBlock([&](int b, int begin, int end) {
    MeasureBlockOf(k, begin, end, wheel_now, &measure_blocks_[static_cast<std::size_t>(b)]);
  });
  const std::vector<model::RobotSample>& state = normalise_ ? state_normalised_ : state_;
  MeasureBlock all;
  for (const MeasureBlock& o : measure_blocks_) {
    all.E = std::max(all.E, o.E);
    all.accel_err = std::max(all.accel_err, o.accel_err);
    all.slip_max = std::max(all.slip_max, o.slip_max);
    all.F_sq = std::max(all.F_sq, o.F_sq);
    all.heading = std::max(all.heading, o.heading);
  }
  // slip's mean square in robot order, as one pass always summed it (a sum's rounding depends on
  // its order; only a rigid-body engine has slip)
  double slip_sq = 0.0;
  for (int i = 0; i < n_ && engine_.reports_slip(); ++i) {
    slip_sq += state_[i].slip_mps.squaredNorm() / (2.0 * n_);
  }
  if (!wheel_now) {
    metrics_.BeginWheelErrors(state, ref, all.E);
    wheel_errors_begun_ = true;
    ForEachBlock([&](int b, int begin, int end) {
      measure_blocks_[static_cast<std::size_t>(b)].wheel =
          metrics_.WheelErrorsOf(state, ref, begin, end);
    });
  }
  for (const MeasureBlock& o : measure_blocks_) metrics_.AddWheelErrors(o.wheel);
  // the trace and the observers get each robot's own wheel speeds: its accelerations, and with a
  // formation its reference, turned back from the normalised ones
  if (normalise_) {
    q_ref_own_.resize(q_ref_.size());
    for (std::size_t i = 0; i < accel_.size(); ++i) accel_[i] /= speed_scale_[i];
    for (std::size_t i = 0; i < q_ref_.size(); ++i) q_ref_own_[i] = q_ref_[i] / speed_scale_[i];
  }
  if (k == 0) E0_ = all.E;
  E_ = all.E;
  metrics_.Record(all.E, saturated_, all.accel_err, all.slip_max, slip_sq);
  if (!formation_) return;
  F_ = std::sqrt(all.F_sq);
  metrics_.RecordFormation(F_, all.heading);
}

// one block of the measure phase: E, the accelerations and their error, slip, and with a formation
// the error of each pose to its slot, on the true state; the wheel errors too when `wheel`
void TickLoop::Impl::MeasureBlockOf(std::int64_t k, int begin, int end, bool wheel,
                                    MeasureBlock* out) {
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  // E and the accelerations on the normalised speeds when the wheels differ (README,
  // "Heterogeneous teams"); the trace keeps each robot's own
  const std::vector<model::RobotSample>& state = normalise_ ? state_normalised_ : state_;
  const std::span<const Eigen::Vector2d> ref = RefSpan();
  MeasureBlock o;
  for (int i = begin; i < end; ++i) {
    const Eigen::Vector2d& r = model::ReferenceOf(ref, static_cast<std::size_t>(i));
    o.E = std::max(o.E, (state[i].q - r).cwiseAbs().maxCoeff());
    accel_[i] = k == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d((state[i].q - q_prev_[i]) / dt_);
    const Eigen::Vector2d& qdot_ref = formation_ ? qdot_ref_[i] : zero;
    o.accel_err = std::max(o.accel_err, (accel_[i] - qdot_ref).cwiseAbs().maxCoeff());
    o.slip_max = std::max(o.slip_max, state_[i].slip_mps.cwiseAbs().maxCoeff());
    q_prev_[i] = state[i].q;
  }
  if (wheel) o.wheel = metrics_.WheelErrorsOf(state, ref, begin, end);
  for (int i = begin; i < end && formation_; ++i) {
    const model::Pose2& sl = slot_poses_[i];
    const double dx = state_[i].x_m - sl.x_m, dy = state_[i].y_m - sl.y_m;
    o.F_sq = std::max(o.F_sq, dx * dx + dy * dy);
    o.heading = std::max(o.heading, std::abs(model::WrapAngle(state_[i].yaw_rad - sl.yaw_rad)));
  }
  *out = o;
}

// log: every observer sees every tick
void TickLoop::Impl::Log(std::int64_t k, double t) {
  const PhaseTimer timer(&profile_.log_s);
  model::TickView view{k, t, state_, tau_, alpha_, accel_, E_, E_ <= spec_.tol * E0_};
  if (formation_) {
    view.slots = slot_poses_;
    view.q_ref = normalise_ ? q_ref_own_ : q_ref_;
    view.leader = leader_;
    view.formation_error = F_;
  }
  for (model::TickObserver* o : options_.observers) o->OnTick(view);
}

// actuate and step: the torque (plus disturbance) is held over [t, t + dt)
core::Status TickLoop::Impl::ActuateAndStep(double t) {
  const PhaseTimer timer(&profile_.engine_s);
  const double torque_std = spec_.noise.torque_std_Nm;
  for (int i = 0; i < n_; ++i) {
    tau_applied_[i] = tau_[i];
    if (torque_std > 0.0) {
      tau_applied_[i][0] += torque_std * gauss_(rng_);
      tau_applied_[i][1] += torque_std * gauss_(rng_);
    }
  }
  core::Status s = engine_.Step(tau_applied_, dt_);
  // the virtual leader moves with the twist in force over the tick: an exact arc
  if (formation_)
    leader_ = model::AdvancePose(leader_, leader_state_.v_mps, leader_state_.omega_radps, dt_);
  if (!s) {
    core::Diagnostic d = s.error();
    d.message = "at t = " + std::to_string(t + dt_) + " s: " + d.message;
    return d;
  }
  return core::Ok{};
}

// begin tick k: sense the state, then check for a signal before the controller is asked (an
// isolated plugin would wait for its answer)
core::Status TickLoop::Impl::Begin() {
  TOCSIM_CHECK(!done_ && !begun_);
  const double t = static_cast<double>(k_) * dt_;
  Sense();
  q_r_ = world_.ReferenceWheelSpeeds(t);
  {
    // the formation's plan needs only what was sensed: made here, so that a caller between
    // Begin and Finish sees this tick's references (timed as control, where the law uses them)
    const PhaseTimer timer(&profile_.control_s);
    Plan(k_, t);
  }
  begun_ = true;
  if ((options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed)) ||
      (options_.poll_stop && options_.poll_stop())) {
    done_ = true;
    return core::Internal("interrupted at t = " + std::to_string(t) + " s; no output was written");
  }
  return core::Ok{};
}

// finish tick k: control, clamp, measure, log, then actuate and step unless it is the last
core::Status TickLoop::Impl::Finish() {
  TOCSIM_CHECK(begun_ && !done_);
  begun_ = false;
  const std::int64_t k = k_;
  const double t = static_cast<double>(k) * dt_;
  // a stop the summary tells (stopped_summary): the run is over, Summarize() returns the error
  const auto end_with = [&](core::Diagnostic d) -> core::Status {
    done_ = true;
    if (!stop_ || options_.stopped_summary == nullptr) return d;
    stopped_ = std::move(d);
    return core::Ok{};
  };
  // a controller stop: the trace ends with the tick before (this one's torques are unusable)
  if (core::Status s = Control(k, t); !s) return end_with(s.error());
  if (core::Status s = Clamp(k, end_, t); !s) return end_with(s.error());
  Measure(k);
  Log(k, t);
  if (k == end_) {
    done_ = true;
    return core::Ok{};
  }
  ++k_;
  if (core::Status s = ActuateAndStep(t); !s) {
    if (s.error().kind != core::ErrorKind::kInternal || options_.stopped_summary == nullptr) {
      done_ = true;
      return s.error();
    }
    stopped_ = s.error();
    const model::RigidReport* rigid = engine_.rigid_report();
    if (rigid && rigid->anomaly) {
      // physics: the failing state is sensed and logged as the last tick
      stop_ = *rigid->anomaly;
      stop_->tick = k + 1;
      end_ = k + 1;
      return core::Ok{};
    }
    stop_ = StateStop(engine_, s.error().message, k + 1, t + dt_);  // not a state worth logging
    done_ = true;
    return core::Ok{};
  }
  if (options_.progress && k % progress_every_ == 0) {
    options_.progress(static_cast<double>(k) / static_cast<double>(ticks_));
  }
  return core::Ok{};
}

core::Result<model::RunSummary> TickLoop::Impl::Summarize() {
  TOCSIM_CHECK(done_);
  if (options_.progress) options_.progress(1.0);
  model::RunSummary summary = Summary();
  if (stopped_) {
    // a run that stopped did not converge, whatever its last band crossing said
    summary.convergence_time_s.reset();
    summary.landing_time_s.reset();
    summary.optimality_ratio.reset();
    summary.stop = stop_;
    *options_.stopped_summary = std::move(summary);
    return *stopped_;
  }
  return summary;
}

// the summary: the world's constants, then what the metrics measured
model::RunSummary TickLoop::Impl::Summary() {
  const control::ResolvedGains g = control::ResolveGains(world_);
  const model::DiffDriveParams& p = world_.params;
  model::RunSummary summary;
  const bool iw = spec_.wheel_inertia;
  // the bound of the plant that runs: rigid bodies always have the wheels' spin inertia
  const bool plant_iw = iw || engine_.simulates_wheel_inertia();
  summary.lower_bound_s = LowerBound(world_, plant_iw);
  summary.max_abs_torque_Nm = max_abs_torque_;
  summary.world = spec_.name;
  summary.engine = engine_.name();
  summary.law = controller_.name();
  summary.n_robots = n_;
  summary.dt_s = dt_;
  summary.duration_s = static_cast<double>(spec_.tick_count()) * dt_;
  summary.tau_max_Nm = tau_max_;
  summary.m = p.m_kg;
  summary.J = p.J_kgm2;
  summary.r = p.r_m;
  summary.b = p.b_m;
  summary.c1 = p.c1(iw);
  summary.c2 = p.c2();
  summary.Iw = p.Iw_kgm2;
  summary.wheel_inertia = iw;
  summary.gain = g.gain;
  summary.alpha_max = g.alpha_max;
  summary.has_noise = spec_.noise.speed_std_radps > 0.0 || spec_.noise.torque_std_Nm > 0.0;
  summary.has_slip = engine_.reports_slip();
  metrics_.Finish(&summary);
  summary.max_hops = world_.graph.max_hops();
  summary.relay_bound_s = InformationBound(world_, plant_iw);
  if (formation_) {
    // T* is a bound for a fixed target; a formation's targets move (ALGORITHM.md section 9)
    summary.formation.emplace();
    metrics_.FinishFormation(formation_->tol_m, &*summary.formation);
    summary.formation->bandwidth_radps = formation_->bandwidth_radps;
    summary.formation->v_bound_mps = formation_->v_bound_mps;
    summary.formation->w_bound_radps = formation_->w_bound_radps;
    summary.optimality_ratio.reset();
  }
  if (const model::RigidReport* rigid = engine_.rigid_report()) summary.rigid = *rigid;
  summary.warnings = RunWarnings(summary);
  summary.profile = profile_;
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  return summary;
}

TickLoop::TickLoop(const model::World& world, engine::Engine& engine,
                   control::Controller& controller, const SimOptions& options)
    : impl_(std::make_unique<Impl>(world, engine, controller, options)) {}

TickLoop::~TickLoop() = default;

core::Status TickLoop::Begin() { return impl_->Begin(); }
core::Status TickLoop::Finish() { return impl_->Finish(); }
core::Result<model::RunSummary> TickLoop::Summarize() { return impl_->Summarize(); }
bool TickLoop::done() const { return impl_->done_; }
bool TickLoop::begun() const { return impl_->begun_; }
std::int64_t TickLoop::tick() const { return impl_->k_; }
double TickLoop::t_s() const { return static_cast<double>(impl_->k_) * impl_->dt_; }
std::span<const Eigen::Vector2d> TickLoop::measured_speeds() const { return impl_->q_meas_; }
std::span<const model::Pose2> TickLoop::measured_poses() const {
  return impl_->reads_pose_ ? std::span<const model::Pose2>(impl_->pose_meas_)
                            : std::span<const model::Pose2>();
}
std::span<const model::RobotSample> TickLoop::state() const { return impl_->state_; }
std::span<const Eigen::Vector2d> TickLoop::reference_speeds() const { return impl_->RefSpan(); }

core::Result<model::RunSummary> Simulate(const model::World& world, engine::Engine& engine,
                                         control::Controller& controller,
                                         const SimOptions& options) {
  TickLoop loop(world, engine, controller, options);
  while (!loop.done()) {
    if (core::Status s = loop.Begin(); !s) return s.error();
    if (core::Status s = loop.Finish(); !s) return s.error();
  }
  return loop.Summarize();
}

}  // namespace tocsim::sim

// The ideal engine: the paper's equations, nothing else (ALGORITHM.md sections 1 and 3).
//
// The state is a structure of arrays (x, y, yaw, wheel speeds): a tick reads the torques and the
// state once and writes the state once, in one fused pass per block of robots, and blocks run on
// all cores. v and omega are not stored: they are V(q) and Omega(q) of the stored wheel
// speeds, the same numbers the array-of-structs engine carried.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/worker_pool.h"
#include "engine/engine.h"

namespace tocsim::engine {
namespace {

/// Robots per block handed to one thread (core::kRobotBlock): big enough that the hand-off costs
/// nothing, small enough that two threads share a million robots evenly.
constexpr int kBlock = core::kRobotBlock;

class IdealEngine final : public Engine {
 public:
  IdealEngine(const model::World& world, const EngineOptions& options)
      : params_(model::PerRobotOf(world, [&](int i) { return world.ParamsOf(i); })),
        wheel_inertia_(world.spec.wheel_inertia),
        Cinv_(model::PerRobotOf(
            world, [&](int i) { return world.ParamsOf(i).Cinv(world.spec.wheel_inertia); })),
        z_m_(model::PerRobotOf(
            world, [&](int i) { return world.robot.BaseRestHeight(world.ParamsOf(i).r_m); })),
        team_params_(world.params),
        team_Cinv_(world.params.Cinv(wheel_inertia_)),
        team_z_m_(world.robot.BaseRestHeight(world.params.r_m)) {
    const std::size_t n = world.spec.robots.size();
    for (std::vector<double>* a : {&x_, &y_, &yaw_, &qR_, &qL_}) a->resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const model::InitialState& s = world.spec.robots[i];
      const Eigen::Vector2d q = params_[i].WheelSpeeds(s.v_mps, s.omega_radps);
      x_[i] = s.x_m;
      y_[i] = s.y_m;
      yaw_[i] = s.yaw_rad;
      qR_[i] = q[0];
      qL_[i] = q[1];
    }
    const int threads = std::min(core::ResolveThreads(options.threads), Blocks());
    if (threads > 1) pool_ = std::make_unique<core::WorkerPool>(threads);
  }

  std::string name() const override { return wheel_inertia_ ? "ideal+Iw" : "ideal"; }
  int size() const override { return static_cast<int>(x_.size()); }
  core::WorkerPool* workers() const override { return pool_.get(); }

  void Sample(std::span<model::RobotSample> out) const override {
    ForEachBlock([&](int, int lo, int hi) {
      if (params_.shared()) {
        SampleRange<true>(out, lo, hi);
      } else {
        SampleRange<false>(out, lo, hi);
      }
    });
  }

  core::Status Step(std::span<const Eigen::Vector2d> tau, double dt) override {
    std::vector<int> first_bad(Blocks(), -1);
    ForEachBlock([&](int b, int lo, int hi) {
      const int bad = StepRange(tau, dt, lo, hi);
      if (bad >= 0) first_bad[b] = bad;
    });
    for (const int i : first_bad) {
      if (i < 0) continue;
      return core::Internal("robot " + std::to_string(i) +
                            ": the ideal model's state became NaN or infinite (check tau_max, "
                            "the gains and the robot's mass and inertia)");
    }
    return core::Ok{};
  }

 private:
  int Blocks() const { return static_cast<int>((x_.size() + kBlock - 1) / kBlock); }

  // fn(block, lo, hi) for every block of robots, on the pool's threads
  template <typename Fn>
  void ForEachBlock(const Fn& fn) const {
    core::ForEachBlock(pool_.get(), size(), kBlock, fn);
  }

  // robots [lo, hi) into out; kShared as StepRangeOf's
  template <bool kShared>
  void SampleRange(std::span<model::RobotSample> out, int lo, int hi) const {
    for (int i = lo; i < hi; ++i) {
      const Eigen::Vector2d q(qR_[i], qL_[i]);
      model::RobotSample& r = out[i];
      r.x_m = x_[i];
      r.y_m = y_[i];
      r.yaw_rad = yaw_[i];
      const std::size_t u = static_cast<std::size_t>(i);
      const model::DiffDriveParams& p = kShared ? team_params_ : params_[u];
      r.z_m = kShared ? team_z_m_ : z_m_[u];  // flat ground: no roll, no pitch
      r.roll_rad = 0.0;
      r.pitch_rad = 0.0;
      r.v_mps = p.V(q);
      r.omega_radps = p.Omega(q);
      r.q = q;
      r.slip_mps.setZero();
    }
  }

  // one tick for robots [lo, hi); returns the first robot whose state is not finite, or -1. A
  // team of identical robots keeps its one C^-1 and parameters in registers (kShared)
  int StepRange(std::span<const Eigen::Vector2d> tau, double dt, int lo, int hi) {
    return params_.shared() ? StepRangeOf<true>(tau, dt, lo, hi)
                            : StepRangeOf<false>(tau, dt, lo, hi);
  }

  template <bool kShared>
  int StepRangeOf(std::span<const Eigen::Vector2d> tau, double dt, int lo, int hi) {
    // 3-point Gauss-Legendre nodes and weights on [0, 1]: exact for polynomials of degree 5
    static const double kNode[3] = {0.5 - std::sqrt(15.0) / 10.0, 0.5,
                                    0.5 + std::sqrt(15.0) / 10.0};
    static const double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    int bad = -1;
    for (int i = lo; i < hi; ++i) {
      // exact ZOH update: q_{k+1} = q_k + dt C^-1 tau_k (ALGORITHM.md section 3)
      const Eigen::Vector2d q0(qR_[i], qL_[i]);
      const std::size_t u = static_cast<std::size_t>(i);
      const model::DiffDriveParams& p = kShared ? team_params_ : params_[u];
      const Eigen::Vector2d qdot = (kShared ? team_Cinv_ : Cinv_[u]) * tau[i];
      const Eigen::Vector2d q1 = q0 + dt * qdot;
      // v and omega are linear over the tick, so yaw is quadratic and exact; the position
      // integrals of v cos(yaw), v sin(yaw) use Gauss-Legendre quadrature
      const double v0 = p.V(q0), w0 = p.Omega(q0);
      const double v1 = p.V(q1), w1 = p.Omega(q1);
      const double yaw = yaw_[i];
      double dx = 0.0, dy = 0.0;
      for (int g = 0; g < 3; ++g) {
        const double s = kNode[g] * dt;
        const double v = v0 + (v1 - v0) * kNode[g];
        const double a = yaw + w0 * s + 0.5 * (w1 - w0) * kNode[g] * s;
        dx += kWeight[g] * v * std::cos(a);
        dy += kWeight[g] * v * std::sin(a);
      }
      x_[i] += dt * dx;
      y_[i] += dt * dy;
      yaw_[i] = yaw + dt * 0.5 * (w0 + w1);
      qR_[i] = q1[0];
      qL_[i] = q1[1];
      if (bad < 0 && !std::isfinite(x_[i] + y_[i] + yaw_[i] + q1[0] + q1[1])) bad = i;
    }
    return bad;
  }

  // per robot in a heterogeneous team, else one for the team (model/per_robot.h)
  model::PerRobot<model::DiffDriveParams> params_;
  bool wheel_inertia_;  // c1 includes Iw (the world's model.wheel_inertia)
  model::PerRobot<Eigen::Matrix2d> Cinv_;
  model::PerRobot<double> z_m_;  // base height at rest: the ideal robots never leave the plane
  // a team of identical robots' one set, as members (what the shared path reads)
  model::DiffDriveParams team_params_;
  Eigen::Matrix2d team_Cinv_;
  double team_z_m_;
  std::vector<double> x_, y_, yaw_, qR_, qL_;  // per robot (m, m, rad, rad/s, rad/s)
  std::unique_ptr<core::WorkerPool> pool_;
};

}  // namespace

std::unique_ptr<Engine> MakeIdealEngine(const model::World& world, const EngineOptions& options) {
  return std::make_unique<IdealEngine>(world, options);
}

}  // namespace tocsim::engine

// The ideal engine: the paper's equations, nothing else (ALGORITHM.md sections 1 and 3).
#include <cmath>
#include <string>
#include <vector>

#include "engine/engine.h"

namespace tocsim::engine {
namespace {

class IdealEngine final : public Engine {
 public:
  explicit IdealEngine(const model::World& world)
      : params_(world.params), Cinv_(world.params.Cinv()) {
    robots_.reserve(world.spec.robots.size());
    for (const model::InitialState& s : world.spec.robots) {
      model::RobotSample r;
      r.x_m = s.x_m;
      r.y_m = s.y_m;
      r.yaw_rad = s.yaw_rad;
      r.z_m = world.robot.BaseRestHeight(world.params.r_m);  // flat ground: no roll, no pitch
      r.q = params_.WheelSpeeds(s.v_mps, s.omega_radps);
      r.v_mps = params_.V(r.q);
      r.omega_radps = params_.Omega(r.q);
      robots_.push_back(r);
    }
  }

  std::string name() const override { return params_.wheel_inertia ? "ideal+Iw" : "ideal"; }
  int size() const override { return static_cast<int>(robots_.size()); }

  void Sample(std::span<model::RobotSample> out) const override {
    std::copy(robots_.begin(), robots_.end(), out.begin());
  }

  core::Status Step(std::span<const Eigen::Vector2d> tau, double dt) override {
    // 3-point Gauss-Legendre nodes and weights on [0, 1]: exact for polynomials of degree 5
    static const double kNode[3] = {0.5 - std::sqrt(15.0) / 10.0, 0.5, 0.5 + std::sqrt(15.0) / 10.0};
    static const double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      model::RobotSample& r = robots_[i];
      // exact ZOH update: q_{k+1} = q_k + dt C^-1 tau_k (ALGORITHM.md section 3)
      const Eigen::Vector2d qdot = Cinv_ * tau[i];
      const Eigen::Vector2d q1 = r.q + dt * qdot;
      // v and omega are linear over the tick, so yaw is quadratic and exact; the position
      // integrals of v cos(yaw), v sin(yaw) use Gauss-Legendre quadrature
      const double v0 = r.v_mps, w0 = r.omega_radps;
      const double v1 = params_.V(q1), w1 = params_.Omega(q1);
      double dx = 0.0, dy = 0.0;
      for (int g = 0; g < 3; ++g) {
        const double s = kNode[g] * dt;
        const double v = v0 + (v1 - v0) * kNode[g];
        const double yaw = r.yaw_rad + w0 * s + 0.5 * (w1 - w0) * kNode[g] * s;
        dx += kWeight[g] * v * std::cos(yaw);
        dy += kWeight[g] * v * std::sin(yaw);
      }
      r.x_m += dt * dx;
      r.y_m += dt * dy;
      r.yaw_rad += dt * 0.5 * (w0 + w1);
      r.q = q1;
      r.v_mps = v1;
      r.omega_radps = w1;
      if (!std::isfinite(r.x_m + r.y_m + r.yaw_rad + q1[0] + q1[1])) {
        return core::Internal("robot " + std::to_string(i) +
                              ": the ideal model's state became NaN or infinite (check tau_max, "
                              "the gains and the robot's mass and inertia)");
      }
    }
    return core::Ok{};
  }

 private:
  model::DiffDriveParams params_;
  Eigen::Matrix2d Cinv_;
  std::vector<model::RobotSample> robots_;
};

}  // namespace

std::unique_ptr<Engine> MakeIdealEngine(const model::World& world) {
  return std::make_unique<IdealEngine>(world);
}

}  // namespace tocsim::engine

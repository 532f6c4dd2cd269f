#include "api/function_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/check.h"

namespace tocsim::api {

namespace {

// Eigen's 2-vectors as the API's flat [wR0, wL0, wR1, ...]
void Flatten(std::span<const Eigen::Vector2d> from, std::vector<double>* to) {
  for (std::size_t i = 0; i < from.size(); ++i) {
    (*to)[2 * i] = from[i][0];
    (*to)[2 * i + 1] = from[i][1];
  }
}

void Unflatten(const std::vector<double>& from, std::span<Eigen::Vector2d> to) {
  for (std::size_t i = 0; i < to.size(); ++i) to[i] = {from[2 * i], from[2 * i + 1]};
}

}  // namespace

std::optional<std::string> NonFiniteTorque(std::span<const double> tau, std::int64_t tick,
                                           double t_s) {
  for (std::size_t c = 0; c < tau.size(); ++c) {
    if (std::isfinite(tau[c])) continue;
    char text[160];
    std::snprintf(text, sizeof text,
                  "tick %lld (t = %g s), robot %zu: the controller returned %s = %g",
                  static_cast<long long>(tick), t_s, c / 2, c % 2 == 0 ? "tauR" : "tauL", tau[c]);
    return std::string(text) + " (torques must be finite)";
  }
  return std::nullopt;
}

FunctionController::FunctionController(ControlFn fn, std::string name, int n_robots, double dt_s)
    : fn_(std::move(fn)),
      name_(std::move(name)),
      dt_s_(dt_s),
      q_(2 * n_robots),
      tau_(2 * n_robots),
      alpha_(n_robots),
      pose_(3 * n_robots),
      q_ref_(2 * n_robots),
      qdot_ref_(2 * n_robots) {}

void FunctionController::Compute(const control::TickInput& in, std::span<Eigen::Vector2d> tau,
                                 std::span<double> alpha) {
  TOCSIM_CHECK(tau.size() * 2 == tau_.size() && (in.pose.empty() || in.pose.size() == tau.size()));
  const auto tick = static_cast<std::int64_t>(std::llround(in.t_s / dt_s_));
  Flatten(in.q, &q_);
  std::fill(tau_.begin(), tau_.end(), 0.0);
  std::fill(alpha_.begin(), alpha_.end(), 1.0);
  TickInput input{tick, in.t_s, q_, {in.q_r[0], in.q_r[1]}, {in.qdot_r[0], in.qdot_r[1]}};
  // the poses, and with a formation the plan and the leader (ALGORITHM.md section 9)
  for (std::size_t i = 0; i < in.pose.size(); ++i) {
    pose_[3 * i] = in.pose[i].x_m;
    pose_[3 * i + 1] = in.pose[i].y_m;
    pose_[3 * i + 2] = in.pose[i].yaw_rad;
  }
  if (!in.pose.empty()) input.pose = pose_;
  if (!in.q_ref.empty() && in.leader != nullptr) {
    Flatten(in.q_ref, &q_ref_);
    Flatten(in.qdot_ref, &qdot_ref_);
    const model::LeaderState& l = *in.leader;
    leader_ = {l.pose.x_m, l.pose.y_m, l.pose.yaw_rad, l.v_mps, l.omega_radps};
    input.q_ref = q_ref_;
    input.qdot_ref = qdot_ref_;
    input.leader = leader_;
  }
  try {
    fn_(input, tau_, alpha_);
  } catch (const Interrupt& e) {
    thrown_ = std::current_exception();
    interrupted_ = true;
    failure_ = "tick " + std::to_string(tick) + ": " + e.what();
  } catch (const std::exception& e) {
    thrown_ = std::current_exception();
    failure_ = "tick " + std::to_string(tick) + ": " + e.what();
  } catch (...) {
    thrown_ = std::current_exception();
    failure_ = "tick " + std::to_string(tick) + ": an exception was thrown";
  }
  if (!failure_) {
    failure_ = NonFiniteTorque(tau_, tick, in.t_s);
    const auto bad =
        std::find_if(tau_.begin(), tau_.end(), [](double v) { return !std::isfinite(v); });
    if (failure_ && bad != tau_.end()) failure_robot_ = static_cast<int>((bad - tau_.begin()) / 2);
  }
  Unflatten(tau_, tau);
  std::copy(alpha_.begin(), alpha_.end(), alpha.begin());
}

GivenController::GivenController(std::string name, int n_robots)
    : name_(std::move(name)), tau_(2 * n_robots), alpha_(n_robots, 1.0) {}

void GivenController::Compute(const control::TickInput&, std::span<Eigen::Vector2d> tau,
                              std::span<double> alpha) {
  Unflatten(tau_, tau);
  std::copy(alpha_.begin(), alpha_.end(), alpha.begin());
}

void GivenController::Give(std::span<const double> tau, std::span<const double> alpha) {
  TOCSIM_CHECK(tau.size() == tau_.size() && (alpha.empty() || alpha.size() == alpha_.size()));
  std::copy(tau.begin(), tau.end(), tau_.begin());
  if (alpha.empty()) {
    std::fill(alpha_.begin(), alpha_.end(), 1.0);
  } else {
    std::copy(alpha.begin(), alpha.end(), alpha_.begin());
  }
}

}  // namespace tocsim::api

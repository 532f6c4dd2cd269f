#include "sim/metrics.h"

#include <algorithm>
#include <cmath>

namespace tocsim::sim {

std::optional<std::int64_t> ConvergenceTick(const std::vector<double>& errors, double tol) {
  if (errors.empty()) return std::nullopt;
  const double e0 = errors.front();
  if (e0 == 0.0) return 0;
  const double band = tol * e0;
  // the last tick outside the band; convergence is the tick after it
  std::int64_t last_out = -1;
  for (std::int64_t k = static_cast<std::int64_t>(errors.size()) - 1; k >= 0; --k) {
    if (errors[k] > band) {
      last_out = k;
      break;
    }
  }
  if (last_out == static_cast<std::int64_t>(errors.size()) - 1) return std::nullopt;
  return last_out + 1;
}

void Metrics::Record(double error, bool saturated, double accel_error, double slip_max,
                     double slip_sq_mean) {
  errors_.push_back(error);
  saturated_.push_back(saturated ? 1 : 0);
  accel_errors_.push_back(accel_error);
  slip_max_ = std::max(slip_max_, slip_max);
  slip_sq_sum_ += slip_sq_mean;
}

void Metrics::RecordWheelErrors(const std::vector<model::RobotSample>& state,
                                std::span<const Eigen::Vector2d> q_ref, double E) {
  BeginWheelErrors(state, q_ref, E);
  AddWheelErrors(WheelErrorsOf(state, q_ref, 0, state.size()));
}

void Metrics::BeginWheelErrors(const std::vector<model::RobotSample>& state,
                               std::span<const Eigen::Vector2d> q_ref, double E) {
  if (have_e0_) return;
  const std::size_t n = state.size();
  have_e0_ = true;
  wheel_e0_ = E;
  e0_sign_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d s = (state[i].q - model::ReferenceOf(q_ref, i)).cwiseSign();
    e0_sign_[i] = {static_cast<signed char>(s[0]), static_cast<signed char>(s[1])};
  }
  side_.assign(2 * n, 0);
  crossings_.assign(2 * n, 0);
}

Metrics::WheelErrors Metrics::WheelErrorsOf(const std::vector<model::RobotSample>& state,
                                            std::span<const Eigen::Vector2d> q_ref,
                                            std::size_t begin, std::size_t end) {
  WheelErrors out;
  const double band = tol_ * wheel_e0_;
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector2d e = state[i].q - model::ReferenceOf(q_ref, i);
    const Eigen::Vector2d sign(e0_sign_[i][0], e0_sign_[i][1]);
    out.overshoot = std::max(out.overshoot, (-e.cwiseProduct(sign)).maxCoeff());
    for (std::size_t w = 0; w < 2; ++w) {
      const int now = e[w] > band ? 1 : (e[w] < -band ? -1 : 0);
      signed char& side = side_[2 * i + w];
      if (now != 0 && side != 0 && now != side) {
        out.max_crossings = std::max(out.max_crossings, ++crossings_[2 * i + w]);
      }
      if (now != 0) side = static_cast<signed char>(now);
    }
  }
  return out;
}

void Metrics::AddWheelErrors(const WheelErrors& w) {
  overshoot_ = std::max(overshoot_, w.overshoot);
  max_crossings_ = std::max(max_crossings_, w.max_crossings);
}

void Metrics::RecordFormation(double error_m, double heading_error_rad) {
  formation_errors_.push_back(error_m);
  heading_error_max_ = std::max(heading_error_max_, heading_error_rad);
}

void Metrics::FinishFormation(double tol_m, model::FormationReport* f) const {
  const std::vector<double>& F = formation_errors_;
  const std::int64_t n = static_cast<std::int64_t>(F.size());
  f->tol_m = tol_m;
  f->heading_error_max_rad = heading_error_max_;
  if (n == 0) return;
  f->final_error_m = F.back();
  f->max_error_m = *std::max_element(F.begin(), F.end());
  // settled: the first tick after which F <= tol for the rest of the run
  std::int64_t k = n;
  while (k > 0 && F[static_cast<std::size_t>(k - 1)] <= tol_m) --k;
  f->settle_time_s.reset();
  if (k < n) f->settle_time_s = static_cast<double>(k) * dt_;
  // RMS over the last second (the whole run when shorter)
  const std::int64_t from =
      std::max<std::int64_t>(0, n - static_cast<std::int64_t>(std::llround(1.0 / dt_)));
  double sq = 0.0;
  for (std::int64_t j = from; j < n; ++j)
    sq += F[static_cast<std::size_t>(j)] * F[static_cast<std::size_t>(j)];
  f->rms_error_last_s_m = std::sqrt(sq / static_cast<double>(n - from));
}

void Metrics::Finish(model::RunSummary* s) const {
  const std::int64_t n = static_cast<std::int64_t>(errors_.size());
  s->ticks = n > 0 ? n - 1 : 0;  // control steps; the run has one more sample than steps
  s->E0 = E0();
  s->final_error = n > 0 ? errors_.back() : 0.0;
  const std::optional<std::int64_t> kc = ConvergenceTick(errors_, tol_);
  s->convergence_time_s.reset();
  if (kc) s->convergence_time_s = static_cast<double>(*kc) * dt_;
  // landed: the first tick at which E reaches 1e-9 E0 (a 2 % band reads 0.98 T* as beating T*)
  s->landing_time_s.reset();
  for (std::int64_t k = 0; k < n; ++k) {
    if (errors_[k] <= kLandedFraction * s->E0) {
      s->landing_time_s = static_cast<double>(k) * dt_;
      break;
    }
  }
  if (s->convergence_time_s && s->lower_bound_s > 0.0) {
    s->optimality_ratio = *s->convergence_time_s / s->lower_bound_s;
  }

  // saturated fraction: ticks before t_c (all applied ticks when the run never settles; the last
  // sample's torque is never applied)
  const std::int64_t before = kc ? *kc : n - 1;
  if (before > 0) {
    std::int64_t sat = 0;
    for (std::int64_t k = 0; k < before; ++k) sat += saturated_[k];
    s->saturated_fraction = static_cast<double>(sat) / static_cast<double>(before);
  }

  // steady state: after t_c, or over the last second when not converged
  const std::int64_t last_second =
      std::max<std::int64_t>(0, n - static_cast<std::int64_t>(std::llround(1.0 / dt_)));
  const std::int64_t from = kc ? std::min(*kc, n - 1) : last_second;
  s->steady.from_t_s = static_cast<double>(from) * dt_;
  // the acceleration scale is the first tick's largest wheel-acceleration error
  const double accel_scale = n > 1 ? accel_errors_[1] : 0.0;
  // reversals: torque sign flips strictly after the window starts (both ticks inside it)
  s->reversals = 0;
  for (std::size_t k = static_cast<std::size_t>(from) + 1; k < reversed_.size(); ++k) {
    s->reversals += reversed_[k];
  }
  double e_max = 0, e_sq = 0, a_max = 0, a_sq = 0;
  std::int64_t sat = 0, count = 0;
  for (std::int64_t k = std::max<std::int64_t>(from, 1); k < n; ++k, ++count) {
    const double e = s->E0 > 0 ? errors_[k] / s->E0 : 0.0;
    const double a = accel_scale > 0 ? accel_errors_[k] / accel_scale : 0.0;
    e_max = std::max(e_max, e);
    a_max = std::max(a_max, a);
    e_sq += e * e;
    a_sq += a * a;
    sat += saturated_[k];
  }
  if (count > 0) {
    s->steady.speed_error_max_rel = e_max;
    s->steady.speed_error_rms_rel = std::sqrt(e_sq / static_cast<double>(count));
    s->steady.accel_error_max_rel = a_max;
    s->steady.accel_error_rms_rel = std::sqrt(a_sq / static_cast<double>(count));
    s->steady.torque_saturated_fraction = static_cast<double>(sat) / static_cast<double>(count);
  }
  s->slip_max_mps = slip_max_;
  s->slip_rms_mps = n > 0 ? std::sqrt(slip_sq_sum_ / static_cast<double>(n)) : 0.0;
  s->overshoot_rel = wheel_e0_ > 0.0 ? overshoot_ / wheel_e0_ : 0.0;
  s->max_crossings = max_crossings_;
}

}  // namespace tocsim::sim

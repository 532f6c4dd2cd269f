// `timeopt`: the paper's time-optimal law (eq. 20 with K_EXT = alpha I, Fig. 7). One global alpha
// puts the busiest motor of the whole team at tau_max; it needs every robot's torque (centralised).
#include <algorithm>
#include <vector>

#include "control/law_table.h"
#include "control/nominal_torques.h"
#include "core/worker_pool.h"
#include "model/law.h"

namespace tocsim::control {
namespace {

class TimeOpt final : public Controller {
 public:
  explicit TimeOpt(const ControlSetup& setup)
      : setup_(setup), C_(setup.LawC()), tau_max_(setup.TauMax()), tau0_(setup.graph->size()) {}
  std::string name() const override { return std::string(model::LawName(model::Law::kTimeOpt)); }
  bool reads_pose() const override { return false; }
  bool reads_pitch_rate() const override { return false; }
  void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    const bool formation = !in.q_ref.empty();
    if (formation) {
      FormationNominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_ref, tau0_, in.workers);
    } else {
      NominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_r, in.qdot_r, tau0_, in.workers);
    }
    // scale so the busiest motor of the team sits at tau_max, capped at alpha_max; in a team
    // whose limits differ, the motor busiest against its own limit sits at that limit (the
    // largest |tau0| / tau_max,i); a maximum, so the blocks' order does not matter
    const int n = static_cast<int>(tau0_.size());
    const bool shared = tau_max_.shared();
    peaks_.assign(static_cast<std::size_t>((n + kLawBlock - 1) / kLawBlock), 0.0);
    core::ForEachBlock(in.workers, n, kLawBlock, [&](int b, int begin, int end) {
      double peak = 0.0;
      for (int i = begin; i < end; ++i) {
        const double t = tau0_[i].cwiseAbs().maxCoeff();
        peak = std::max(peak, shared ? t : t / tau_max_[i]);
      }
      peaks_[static_cast<std::size_t>(b)] = peak;
    });
    double peak = 0.0;
    for (const double p : peaks_) peak = std::max(peak, p);
    const double a = SaturatingGain(peak, shared ? tau_max_[0] : 1.0, setup_.alpha_max);
    core::ForEachBlock(in.workers, n, kLawBlock, [&](int, int begin, int end) {
      for (int i = begin; i < end; ++i) {
        tau[i] =
            formation ? WithFeedforward(C_[i], in.qdot_ref[i], a, tau0_[i]) : Scaled(a, tau0_[i]);
        alpha[i] = a;
      }
    });
  }

 private:
  ControlSetup setup_;
  model::PerRobot<Eigen::Matrix2d> C_;
  model::PerRobot<double> tau_max_;
  std::vector<Eigen::Vector2d> tau0_;
  std::vector<double> peaks_;  // per block of kLawBlock robots
};

}  // namespace

std::unique_ptr<Controller> MakeTimeOpt(const ControlSetup& setup) {
  return std::make_unique<TimeOpt>(setup);
}

}  // namespace tocsim::control

// `timeopt`: the paper's time-optimal law (eq. 20 with K_EXT = alpha I, Fig. 7). One global alpha
// puts the busiest motor of the whole team at tau_max; it needs every robot's torque (centralised).
#include <algorithm>
#include <vector>

#include "control/law_table.h"
#include "control/nominal_torques.h"
#include "model/law.h"

namespace tocsim::control {
namespace {

class TimeOpt final : public Controller {
 public:
  explicit TimeOpt(const ControlSetup& setup)
      : setup_(setup), C_(setup.LawC()), tau_max_(setup.TauMax()), tau0_(setup.graph->size()) {}
  std::string name() const override { return std::string(model::LawName(model::Law::kTimeOpt)); }
  void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    const bool formation = !in.q_ref.empty();
    if (formation) {
      FormationNominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_ref, tau0_);
    } else {
      NominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_r, in.qdot_r, tau0_);
    }
    // scale so the busiest motor of the team sits at tau_max, capped at alpha_max; in a team
    // whose limits differ, the motor busiest against its own limit sits at that limit
    double a = 0.0;
    if (tau_max_.shared()) {
      double peak = 0.0;
      for (const Eigen::Vector2d& t : tau0_) peak = std::max(peak, t.cwiseAbs().maxCoeff());
      a = SaturatingGain(peak, tau_max_[0], setup_.alpha_max);
    } else {
      double peak = 0.0;  // the largest |tau0| / tau_max,i
      for (std::size_t i = 0; i < tau0_.size(); ++i) {
        peak = std::max(peak, tau0_[i].cwiseAbs().maxCoeff() / tau_max_[i]);
      }
      a = SaturatingGain(peak, 1.0, setup_.alpha_max);
    }
    for (std::size_t i = 0; i < tau0_.size(); ++i) {
      tau[i] =
          formation ? WithFeedforward(C_[i], in.qdot_ref[i], a, tau0_[i]) : Scaled(a, tau0_[i]);
      alpha[i] = a;
    }
  }

 private:
  ControlSetup setup_;
  model::PerRobot<Eigen::Matrix2d> C_;
  model::PerRobot<double> tau_max_;
  std::vector<Eigen::Vector2d> tau0_;
};

}  // namespace

std::unique_ptr<Controller> MakeTimeOpt(const ControlSetup& setup) {
  return std::make_unique<TimeOpt>(setup);
}

}  // namespace tocsim::control

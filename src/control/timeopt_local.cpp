// `timeopt-local`: our distributed variant (ALGORITHM.md section 4). Each robot scales its own
// nominal torque so its own busiest motor sits at tau_max; it needs only its neighbours' speeds.
// Converges on any graph with a spanning forest rooted at the pinned set: diag(alpha) H is a
// positive diagonal scaling of a nonsingular M-matrix.
#include <vector>

#include "control/law_table.h"
#include "control/nominal_torques.h"
#include "core/worker_pool.h"
#include "model/law.h"

namespace tocsim::control {
namespace {

class TimeOptLocal final : public Controller {
 public:
  explicit TimeOptLocal(const ControlSetup& setup)
      : setup_(setup), C_(setup.LawC()), tau_max_(setup.TauMax()) {}
  std::string name() const override {
    return std::string(model::LawName(model::Law::kTimeOptLocal));
  }
  bool reads_pose() const override { return false; }
  bool reads_pitch_rate() const override { return false; }
  void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    const bool formation = !in.q_ref.empty();
    if (formation) {
      FormationNominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_ref, tau, in.workers);
    } else {
      NominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_r, in.qdot_r, tau, in.workers);
    }
    // per robot: scale so this robot's busiest motor sits at tau_max, capped at alpha_max
    const int n = static_cast<int>(tau.size());
    core::ForEachBlock(in.workers, n, kLawBlock, [&](int, int begin, int end) {
      for (int i = begin; i < end; ++i) {
        const double a =
            SaturatingGain(tau[i].cwiseAbs().maxCoeff(), tau_max_[i], setup_.alpha_max);
        tau[i] = formation ? WithFeedforward(C_[i], in.qdot_ref[i], a, tau[i]) : Scaled(a, tau[i]);
        alpha[i] = a;
      }
    });
  }

 private:
  ControlSetup setup_;
  model::PerRobot<Eigen::Matrix2d> C_;
  model::PerRobot<double> tau_max_;
};

}  // namespace

std::unique_ptr<Controller> MakeTimeOptLocal(const ControlSetup& setup) {
  return std::make_unique<TimeOptLocal>(setup);
}

}  // namespace tocsim::control

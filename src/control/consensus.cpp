// `consensus`: the paper's baseline (Fig. 6), alpha = 1 for every robot. With `gain: auto` it is
// the fair saturated-linear baseline of ALGORITHM.md section 7 (the loop's clamp saturates it).
#include <algorithm>

#include "control/law_table.h"
#include "control/nominal_torques.h"
#include "model/law.h"

namespace tocsim::control {
namespace {

class Consensus final : public Controller {
 public:
  explicit Consensus(const ControlSetup& setup) : setup_(setup), C_(setup.LawC()) {}
  std::string name() const override { return std::string(model::LawName(model::Law::kConsensus)); }
  bool reads_pose() const override { return false; }
  bool reads_pitch_rate() const override { return false; }
  void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    std::fill(alpha.begin(), alpha.end(), 1.0);
    if (in.q_ref.empty()) {
      NominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_r, in.qdot_r, tau, in.workers);
      return;
    }
    // the inner loop of a formation: per-robot references, the feedforward unscaled
    FormationNominalTorques(*setup_.graph, C_, setup_.gain, in.q, in.q_ref, tau, in.workers);
    for (std::size_t i = 0; i < tau.size(); ++i) {
      tau[i] = WithFeedforward(C_[i], in.qdot_ref[i], 1.0, tau[i]);
    }
  }

 private:
  ControlSetup setup_;
  model::PerRobot<Eigen::Matrix2d> C_;
};

}  // namespace

std::unique_ptr<Controller> MakeConsensus(const ControlSetup& setup) {
  return std::make_unique<Consensus>(setup);
}

}  // namespace tocsim::control

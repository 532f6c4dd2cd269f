#include "control/nominal_torques.h"

#include <algorithm>
#include <cmath>

#include "core/worker_pool.h"

namespace tocsim::control {

void NominalTorques(const model::Graph& graph, const model::PerRobot<Eigen::Matrix2d>& C, double k,
                    std::span<const Eigen::Vector2d> q, const Eigen::Vector2d& q_r,
                    const Eigen::Vector2d& qdot_r, std::span<Eigen::Vector2d> tau0,
                    core::WorkerPool* workers) {
  core::ForEachBlock(workers, graph.size(), kLawBlock, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      // pinning term p_i e_i, then the neighbour terms sum (e_i - e_j) = sum (q_i - q_j)
      const Eigen::Vector2d e_i = q[i] - q_r;
      Eigen::Vector2d s = graph.pinned(i) ? e_i : Eigen::Vector2d::Zero();
      for (int j : graph.in_neighbors(i)) s += q[i] - q[j];
      // desired wheel accelerations u_i (eq. 20), then torques through tau = C qdot (eq. 10)
      const Eigen::Vector2d u = qdot_r - k * s;
      tau0[i] = C[static_cast<std::size_t>(i)] * u;
    }
  });
}

void FormationNominalTorques(const model::Graph& graph, const model::PerRobot<Eigen::Matrix2d>& C,
                             double k, std::span<const Eigen::Vector2d> q,
                             std::span<const Eigen::Vector2d> q_ref,
                             std::span<Eigen::Vector2d> tau0, core::WorkerPool* workers) {
  core::ForEachBlock(workers, graph.size(), kLawBlock, [&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      // the pinning and neighbour terms on each robot's error against its own reference
      const Eigen::Vector2d e_i = q[i] - q_ref[i];
      Eigen::Vector2d s = graph.pinned(i) ? e_i : Eigen::Vector2d::Zero();
      for (int j : graph.in_neighbors(i)) s += e_i - (q[j] - q_ref[j]);
      tau0[i] = C[static_cast<std::size_t>(i)] * (-k * s);
    }
  });
}

Eigen::Vector2d WithFeedforward(const Eigen::Matrix2d& C, const Eigen::Vector2d& qdot_ref,
                                double alpha, const Eigen::Vector2d& tau0) {
  return C * qdot_ref + Scaled(alpha, tau0);
}

double SaturatingGain(double max_abs_tau0, double tau_max, double alpha_max) {
  if (!(max_abs_tau0 > 0.0)) return alpha_max;
  return std::min(tau_max / max_abs_tau0, alpha_max);
}

Eigen::Vector2d Scaled(double alpha, const Eigen::Vector2d& tau0) {
  return {tau0[0] == 0.0 ? 0.0 : alpha * tau0[0], tau0[1] == 0.0 ? 0.0 : alpha * tau0[1]};
}

}  // namespace tocsim::control

#pragma once
/// \file The consensus law of the paper, eq. 20: the nominal torques the paper's laws scale
/// (consensus.cpp, timeopt.cpp and timeopt_local.cpp each add their alpha; relay has its own).

#include <span>

#include <Eigen/Core>

#include "core/worker_pool.h"
#include "model/graph.h"
#include "model/per_robot.h"

namespace tocsim::control {

/// The built-in laws' per-robot loops run over blocks of robots (core::kRobotBlock), on the tick
/// loop's threads when it lends them (TickInput::workers); a reduction over the team is combined
/// block by block in order, so no result depends on the thread count.
inline constexpr int kLawBlock = core::kRobotBlock;

/// Nominal torques tau_i^0 = C u_i with u_i = qdot_r - k [p_i e_i + sum_{j in N_i} (e_i - e_j)],
/// e_i = q_i - q_r (paper eq. 20, ALGORITHM.md section 4). One entry per robot; C[i] is robot
/// i's C (one for the team of identical robots).
void NominalTorques(const model::Graph& graph, const model::PerRobot<Eigen::Matrix2d>& C, double k,
                    std::span<const Eigen::Vector2d> q, const Eigen::Vector2d& q_r,
                    const Eigen::Vector2d& qdot_r, std::span<Eigen::Vector2d> tau0,
                    core::WorkerPool* workers = nullptr);

/// The inner loop of a formation (ALGORITHM.md section 9): tau_i^0 = C (-k [p_i e_i + sum_{j in
/// N_i} (e_i - e_j)]) with each robot's own reference, e_i = q_i - q_i*, and no feedforward (it is
/// added unscaled by WithFeedforward).
void FormationNominalTorques(const model::Graph& graph, const model::PerRobot<Eigen::Matrix2d>& C,
                             double k, std::span<const Eigen::Vector2d> q,
                             std::span<const Eigen::Vector2d> q_ref,
                             std::span<Eigen::Vector2d> tau0, core::WorkerPool* workers = nullptr);

/// C qdot_i* + alpha tau_i^0: the formation's feedforward enters unscaled (ALGORITHM.md section 9).
Eigen::Vector2d WithFeedforward(const Eigen::Matrix2d& C, const Eigen::Vector2d& qdot_ref,
                                double alpha, const Eigen::Vector2d& tau0);

/// alpha that puts the largest of |tau0| at tau_max, capped at alpha_max; alpha_max when the
/// largest is zero (nothing to do).
double SaturatingGain(double max_abs_tau0, double tau_max, double alpha_max);

/// alpha * tau0, exactly zero where tau0 is zero (so an infinite alpha never makes NaN).
Eigen::Vector2d Scaled(double alpha, const Eigen::Vector2d& tau0);

}  // namespace tocsim::control

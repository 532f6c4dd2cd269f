#include "engine/bullet/support.h"

#include <algorithm>
#include <string>

#include "engine/bullet/bullet_math.h"
#include "engine/bullet/traction_bound.h"

namespace tocsim::engine {
namespace {

// each robot's least time with its wheel force capped at mu times its load, or T*_i (C + Iw, the
// torque limit, which also holds the turn) if longer, into its support; the team's as T_d is:
// max_i (d_i dt + that)
double TractionBound(const model::World& world,
                     const model::PerRobot<model::DiffDriveParams>& params,
                     const model::PerRobot<TractionModel>& traction,
                     std::vector<model::Support>* support) {
  const model::ReferenceSegment& ref = world.spec.ReferenceAt(0.0);
  const std::vector<int> hops = world.graph.HopsFromPinned();
  double bound = 0.0;
  for (std::size_t i = 0; i < support->size(); ++i) {
    const model::DiffDriveParams& p = params[i];
    const Eigen::Vector2d q_r = p.WheelSpeeds(ref.v_mps, ref.omega_radps);
    const double v_ref = 0.5 * p.r_m * (q_r[0] + q_r[1]);
    const model::InitialState& s = world.spec.robots[i];
    const Eigen::Vector2d q0 = p.WheelSpeeds(s.v_mps, s.omega_radps);
    const double t_star =
        (p.C(true) * (q_r - q0)).cwiseAbs().maxCoeff() / world.TauMaxOf(static_cast<int>(i));
    const double t = std::max(t_star, TractionTime(traction[i], v_ref - s.v_mps));
    (*support)[i].traction_time_s = t;
    bound = std::max(bound, hops[i] * world.spec.dt_s + t);
  }
  return bound;
}

}  // namespace

MeasuredSupport MeasureSupport(const model::World& world, std::span<const RobotHandles> robots,
                               const model::PerRobot<model::DiffDriveParams>& params,
                               const model::PerRobot<double>& rest_height_m,
                               const ContactState& settled) {
  const ContactState& c = settled;
  const model::RobotDescription& robot = world.robot;
  const bool alike = world.spec.variations.empty();
  MeasuredSupport out;
  out.support.resize(robots.size());
  std::vector<TipTorques> tips;
  std::vector<TractionModel> traction;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    // settled: the robot itself, or robot 0 for a robot of a team of identical robots
    const std::size_t from = alike && robots[i].island != robots[0].island ? 0 : i;
    const model::RobotVariation v = alike ? model::RobotVariation{} : world.spec.variations[i];
    const model::DiffDriveParams& p = params[i];
    const MassInBase mass =
        WholeRobotMass(alike ? robot : model::ScaleRobot(robot, v.mass_scale, v.wheel_radius_scale),
                       rest_height_m[i]);
    const double ground_mu = v.friction.value_or(world.spec.ground.friction);
    const double mu_r = robot.links[robots[i].right_link + 1].contact.lateral.value_or(ground_mu);
    const double mu_l = robot.links[robots[i].left_link + 1].contact.lateral.value_or(ground_mu);
    const double n_r = c.ground_N[from][robots[i].right_link + 1];
    const double n_l = c.ground_N[from][robots[i].left_link + 1];
    out.support[i].wheel_load_fraction = (n_r + n_l) / (mass.mass_kg * kGravity_mps2);
    out.support[i].slip_torque_Nm = std::min(mu_r * n_r, mu_l * n_l) * p.r_m;
    if (alike && i > 0) continue;
    // the closed-form onset torques from its casters (robot 0's for identical robots)
    std::optional<double> rear, front;
    for (double x : c.support_x_B[i]) {
      if (x < 0.0) rear = std::min(rear.value_or(x), x);
      if (x > 0.0) front = std::max(front.value_or(x), x);
    }
    tips.push_back(ComputeTipTorques(mass, p, rear, front));
    TractionModel t;
    t.mass = mass;
    t.r_m = p.r_m;
    t.Iw_kgm2 = p.Iw_kgm2;
    t.mu = std::min(mu_r, mu_l);
    t.rest_wheel_N =
        c.ground_N[i][robots[i].right_link + 1] + c.ground_N[i][robots[i].left_link + 1];
    t.rear_x_m = rear;
    t.front_x_m = front;
    t.tau_max_Nm = world.TauMaxOf(static_cast<int>(i));
    traction.push_back(t);
  }
  if (robots.empty()) return out;
  out.tips = alike ? model::PerRobot<TipTorques>(tips[0]) : model::PerRobot<TipTorques>(tips);
  out.traction_bound_s = TractionBound(world, params,
                                       alike ? model::PerRobot<TractionModel>(traction[0])
                                             : model::PerRobot<TractionModel>(traction),
                                       &out.support);
  // a torque the wheels cannot hold at rest: they slip from the first tick
  for (std::size_t i = 0; i < out.support.size(); ++i) {
    const double tau_max = world.TauMaxOf(static_cast<int>(i));
    if (tau_max <= out.support[i].slip_torque_Nm) continue;
    out.slip_at_rest = model::Warning{
        "slip_at_rest", "tau_max " + std::to_string(tau_max) +
                            " N m is above the torque at which robot " + std::to_string(i) +
                            "'s wheels slip at rest (" +
                            std::to_string(out.support[i].slip_torque_Nm) + " N m = mu N r, with " +
                            std::to_string(100.0 * out.support[i].wheel_load_fraction) +
                            " % of its weight on the driven wheels): expect slip"};
    break;  // once: the first robot that will
  }
  return out;
}

}  // namespace tocsim::engine

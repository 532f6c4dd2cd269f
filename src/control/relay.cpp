// `relay`: a law at the physical limit (ALGORITHM.md section 8). Each robot relays the reference
// one hop per tick through messages, estimates its own wheel speeds (a Kalman predictor driven by
// the commanded torque when there is measurement noise) and drives them to the relayed reference
// in minimum time: the busiest wheel at tau_max on a straight line in q, then one deadbeat tick
// that lands exactly at a tick boundary. On rigid bodies it learns each wheel's traction limit
// (encoders and a chassis gyro tell slip from pitch) and keeps its torque under the support
// statics' tip onsets.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "control/law_table.h"
#include "core/check.h"
#include "model/law.h"

namespace tocsim::control {
namespace {

// a message: the relayed reference r_i (2 doubles), then the hop count h_i; with a formation the
// virtual leader (x_L, y_L, yaw_L, v_r, omega_r), then h_i (ALGORITHM.md section 9)
constexpr int kMessage = 3;
constexpr int kFormationMessage = 6;

// slip back-off (step 4): a wheel "did not respond as C predicts" when its measured speed change
// misses dt C^-1 tau by more than kSlipRel of the prediction plus kSlipAbs of a full tick at
// tau_max plus 6 sigma of the noise; its torque limit then drops to kBackOff of the torque that
// slipped (never below kFloor tau_max), and rises by kRise tau_max per tick while it responds
constexpr double kSlipRel = 0.5;
constexpr double kSlipAbs = 0.05;
constexpr double kBackOff = 0.8;
constexpr double kFloor = 0.02;
constexpr double kRise = 0.005;

// tip bound (step 5): the mean wheel torque stays within kTipMargin of the support statics' onsets
// (model/tip_onsets.h). The closed form is exact for rigid contacts on a straight line and leaves
// the caster unloaded at the onset itself; the margin keeps it loaded through what the closed form
// leaves out (the turn's yaw coupling, the chassis's pitch as the load moves).
constexpr double kTipMargin = 0.9;

/// One robot's memory.
struct RelayRobot {
  Eigen::Vector2d r = Eigen::Vector2d::Zero();      ///< relayed reference wheel speeds (rad/s)
  int h = 0;                                        ///< hops from a pinned robot; H_CAP = invalid
  Eigen::Vector2d q_hat = Eigen::Vector2d::Zero();  ///< own wheel-speed estimate (rad/s)
  Eigen::Vector2d P = Eigen::Vector2d::Zero();      ///< its variance per wheel ((rad/s)^2)
  bool sensed = false;                              ///< false until the first measurement
  /// last tick's wheel spin about the axles (rad/s): measured joint speeds plus the pitch rate
  Eigen::Vector2d spin_prev = Eigen::Vector2d::Zero();
  double pitch_rate_prev = 0.0;                        ///< last tick's gyro (rad/s)
  Eigen::Vector2d tau_prev = Eigen::Vector2d::Zero();  ///< last tick's torque (N m)
  Eigen::Vector2d limit = Eigen::Vector2d::Zero();     ///< learned traction limit (N m)
  // formation only: the leader as this robot knows it, and its last wheel-speed reference q_i*
  model::LeaderState leader;
  Eigen::Vector2d q_star_prev = Eigen::Vector2d::Zero();
  bool have_q_star = false;
};

/// What the law knows of one robot, fixed for the run: its model in the speeds the law sees
/// (normalised in a team whose wheels differ, README "Heterogeneous teams") and its noise terms.
struct RelayModel {
  Eigen::Matrix2d C = Eigen::Matrix2d::Identity(), Cinv = Eigen::Matrix2d::Identity();
  double tau_max_Nm = 1.0;
  double r_m = 0.0;          ///< its own wheel radius
  double speed_scale = 1.0;  ///< r_i / r: its speeds as the law sees them over its own
  model::TipTorques tip_onsets;
  model::MassInBase body;
  Eigen::Vector2d Q = Eigen::Vector2d::Zero();            ///< process noise per wheel
  double R = 0.0;                                         ///< measurement noise variance
  Eigen::Vector2d slip_margin = Eigen::Vector2d::Zero();  ///< rad/s per tick
};

RelayModel MakeRelayModel(const ControlSetup& setup, const RobotModel& robot) {
  RelayModel m;
  m.C = robot.params.C(setup.wheel_inertia) / robot.speed_scale;
  m.Cinv = robot.params.Cinv(setup.wheel_inertia) * robot.speed_scale;
  m.tau_max_Nm = robot.tau_max_Nm;
  m.r_m = robot.params.r_m;
  m.speed_scale = robot.speed_scale;
  m.tip_onsets = robot.tip_onsets;
  m.body = robot.body;
  // process noise per wheel: one tick of the torque disturbance (at least 1e-3 tau_max, the
  // model's own uncertainty) through C^-1
  const double w = setup.dt_s * std::max(setup.torque_std_Nm, 1e-3 * m.tau_max_Nm);
  for (int c = 0; c < 2; ++c) m.Q[c] = w * w * m.Cinv.row(c).squaredNorm();
  const double speed_std = setup.speed_std_radps * robot.speed_scale;
  m.R = speed_std * speed_std;
  // what a wheel's speed change may miss the prediction by without counting as slip
  for (int c = 0; c < 2; ++c) {
    const double gain = m.Cinv.row(c).cwiseAbs().sum();
    m.slip_margin[c] = kSlipAbs * setup.dt_s * m.tau_max_Nm * gain +
                       6.0 * std::sqrt(2.0) * speed_std +
                       6.0 * setup.dt_s * setup.torque_std_Nm * gain;
  }
  return m;
}

model::PerRobot<RelayModel> MakeRelayModels(const ControlSetup& setup) {
  if (setup.robots.empty())
    return model::PerRobot<RelayModel>(MakeRelayModel(setup, setup.RobotAt(0)));
  std::vector<RelayModel> each;
  each.reserve(setup.robots.size());
  for (const RobotModel& r : setup.robots) each.push_back(MakeRelayModel(setup, r));
  return model::PerRobot<RelayModel>(std::move(each));
}

class Relay final : public Controller {
 public:
  explicit Relay(const ControlSetup& setup)
      : setup_(setup),
        models_(MakeRelayModels(setup)),
        h_cap_(setup.graph->size()),
        robots_(static_cast<std::size_t>(setup.graph->size())) {
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      robots_[i].h = h_cap_;
      robots_[i].limit = Eigen::Vector2d::Constant(models_[i].tau_max_Nm);
    }
  }

  std::string name() const override { return std::string(model::LawName(model::Law::kRelay)); }
  int message_size() const override { return setup_.formation ? kFormationMessage : kMessage; }

  void Compute(const TickInput& in, std::span<Eigen::Vector2d> tau,
               std::span<double> alpha) override {
    TOCSIM_DCHECK(in.outbox.size() == robots_.size() * static_cast<std::size_t>(message_size()));
    for (int i = 0; i < static_cast<int>(robots_.size()); ++i) {
      RelayRobot& rb = robots_[static_cast<std::size_t>(i)];
      const RelayModel& m = models_[static_cast<std::size_t>(i)];
      if (setup_.formation) {
        UpdateLeader(i, in, &rb);
        FormationTarget(i, in, &rb);
      } else {
        UpdateRelay(i, in, &rb);
        in.outbox[3 * i] = rb.r[0];
        in.outbox[3 * i + 1] = rb.r[1];
        in.outbox[3 * i + 2] = rb.h;
      }
      const Eigen::Vector2d& y = in.q[static_cast<std::size_t>(i)];
      // the wheels' spin about their axles: the encoders read it relative to the chassis, so a
      // chassis pitching at p turns them by -p with no wheel slipping; the gyro adds p back (in
      // the speeds the law sees)
      const double p = in.pitch_rate.empty() ? 0.0 : in.pitch_rate[static_cast<std::size_t>(i)];
      const Eigen::Vector2d spin = y + Eigen::Vector2d::Constant(m.speed_scale * p);
      LearnTraction(m, spin, SwingTorque(m, p, rb.pitch_rate_prev), &rb);
      Estimate(m, y, &rb);
      // drive: nothing before the reference has arrived
      double a = 1.0;
      tau[i] = rb.h == h_cap_ ? Eigen::Vector2d::Zero() : Drive(m, rb, &a);
      tau[i] = tau[i].cwiseMax(-m.tau_max_Nm).cwiseMin(m.tau_max_Nm);
      alpha[i] = a;
      // predict the next tick's speed from the torque just chosen (ZOH, ALGORITHM.md section 3)
      rb.q_hat += setup_.dt_s * m.Cinv * tau[i];
      rb.spin_prev = spin;
      rb.pitch_rate_prev = p;
      rb.tau_prev = tau[i];
    }
  }

 private:
  // the inbox slot (in_ptr[i] + s) of the in-neighbour with the fewest hops heard, its hop count
  // the last double of a `size`-double message; -1 when nothing was heard. Strict: the lowest index
  // wins a tie (in-neighbours ascend)
  int BestInboxSlot(int i, const TickInput& in, int size, double* best_h) const {
    const int first = setup_.graph->in_ptr()[static_cast<std::size_t>(i)];
    const auto neighbours = setup_.graph->in_neighbors(i);
    *best_h = h_cap_;
    int best = -1;
    for (std::size_t s = 0; s < neighbours.size(); ++s) {
      const double h = in.inbox[(first + s) * size + size - 1];  // NaN: nothing heard yet
      if (h < *best_h) {
        *best_h = h;
        best = static_cast<int>(first + s);
      }
    }
    return best;
  }

  // step 1: pinned robots read q_r; the others copy the in-neighbour with the fewest hops
  void UpdateRelay(int i, const TickInput& in, RelayRobot* rb) const {
    if (setup_.graph->pinned(i)) {
      rb->r = in.q_r;
      rb->h = 0;
      return;
    }
    double best_h = h_cap_;
    const int best = BestInboxSlot(i, in, kMessage, &best_h);
    if (best >= 0 && best_h + 1 < h_cap_) {
      rb->r = Eigen::Vector2d(in.inbox[best * kMessage], in.inbox[best * kMessage + 1]);
      rb->h = static_cast<int>(best_h) + 1;
    } else {
      rb->h = h_cap_;
    }
  }

  // formation, step 1: pinned robots know the virtual leader; the others take the fewest-hop
  // neighbour's and carry it one tick forward with the twist it heard (exact until a step)
  void UpdateLeader(int i, const TickInput& in, RelayRobot* rb) const {
    if (setup_.graph->pinned(i)) {
      rb->leader = *in.leader;
      rb->h = 0;
    } else {
      double best_h = h_cap_;
      const int best = BestInboxSlot(i, in, kFormationMessage, &best_h);
      if (best >= 0 && best_h + 1 < h_cap_) {
        const double* m = &in.inbox[static_cast<std::size_t>(best) * kFormationMessage];
        const model::Pose2 heard{m[0], m[1], m[2]};
        rb->leader = {model::AdvancePose(heard, m[3], m[4], setup_.dt_s), m[3], m[4]};
        rb->h = static_cast<int>(best_h) + 1;
      } else {
        rb->h = h_cap_;
      }
    }
    double* out = &in.outbox[static_cast<std::size_t>(i) * kFormationMessage];
    const model::LeaderState& l = rb->leader;
    const double msg[kFormationMessage] = {l.pose.x_m, l.pose.y_m,    l.pose.yaw_rad,
                                           l.v_mps,    l.omega_radps, static_cast<double>(rb->h)};
    std::copy(msg, msg + kFormationMessage, out);
  }

  // formation: the robot's own slot and tracker give q_i*; the drive aims at where it will be at
  // the end of the tick, q_i* + dt qdot_i* (the feedforward of section 9)
  void FormationTarget(int i, const TickInput& in, RelayRobot* rb) const {
    if (rb->h == h_cap_) {
      rb->have_q_star = false;
      return;
    }
    const Formation& f = *setup_.formation;
    const model::Slot slot = model::SlotOf(rb->leader, f.offsets[static_cast<std::size_t>(i)]);
    const Eigen::Vector2d q_star = TrackSlot(f, slot, in.pose[static_cast<std::size_t>(i)]);
    const Eigen::Vector2d qdot = rb->have_q_star
                                     ? Eigen::Vector2d((q_star - rb->q_star_prev) / setup_.dt_s)
                                     : Eigen::Vector2d::Zero();
    rb->r = q_star + setup_.dt_s * qdot;
    rb->q_star_prev = q_star;
    rb->have_q_star = true;
  }

  // step 2: q_hat = y without noise; with it, a per-wheel Kalman update against y
  void Estimate(const RelayModel& m, const Eigen::Vector2d& y, RelayRobot* rb) const {
    if (m.R == 0.0 || !rb->sensed) {
      rb->q_hat = y;
      rb->P = Eigen::Vector2d::Constant(m.R);
      rb->sensed = true;
      return;
    }
    for (int c = 0; c < 2; ++c) {
      const double Pm = rb->P[c] + m.Q[c];
      const double L = Pm / (Pm + m.R);
      rb->q_hat[c] += L * (y[c] - rb->q_hat[c]);
      rb->P[c] = (1.0 - L) * Pm;
    }
  }

  // step 4: compare the last tick's change of wheel spin (encoders plus gyro) with what C
  // predicts for the torque applied; a wheel that missed it slips (its effective inertia is not
  // C's): back its limit off below the torque that slipped, so it grips again; while it responds,
  // let the limit rise
  void LearnTraction(const RelayModel& m, const Eigen::Vector2d& spin, double swing_Nm,
                     RelayRobot* rb) const {
    if (!rb->sensed || !setup_.slip_backoff) return;
    const Eigen::Vector2d predicted =
        setup_.dt_s * m.Cinv * (rb->tau_prev + Eigen::Vector2d::Constant(swing_Nm));
    const Eigen::Vector2d measured = spin - rb->spin_prev;
    for (int c = 0; c < 2; ++c) {
      // slip makes a wheel answer more than C predicts, in the direction of its torque; less
      // (load, the rigid body's own coupling) is not slip
      const double excess = (measured[c] - predicted[c]) * (rb->tau_prev[c] < 0.0 ? -1.0 : 1.0);
      if (rb->tau_prev[c] != 0.0 && excess > kSlipRel * std::abs(predicted[c]) + m.slip_margin[c]) {
        rb->limit[c] = std::max(kFloor * m.tau_max_Nm,
                                std::min(rb->limit[c], kBackOff * std::abs(rb->tau_prev[c])));
      } else {
        rb->limit[c] = std::min(m.tau_max_Nm, rb->limit[c] + kRise * m.tau_max_Nm);
      }
    }
  }

  // step 4, the chassis's share: a chassis that pitches swings the centre of mass about the axle,
  // and the ground force that takes, M a_rel with a_rel = rho_z pdot - rho_x p^2 (rho: the centre
  // of mass from the axle, forward and up; p the gyro's pitch rate), comes from both wheels alike:
  // -M R a_rel / 2 of torque each that C's flat model does not see. 0 with no gyro or no body
  double SwingTorque(const RelayModel& m, double p, double p_prev) const {
    const model::MassInBase& body = m.body;
    if (body.mass_kg == 0.0) return 0.0;
    const double rho_x = body.x_m, rho_z = body.z_ground_m - m.r_m;
    const double p_mid = 0.5 * (p + p_prev);
    const double a_rel = rho_z * (p - p_prev) / setup_.dt_s - rho_x * p_mid * p_mid;
    return -0.5 * body.mass_kg * m.r_m * a_rel;
  }

  // step 3: the busiest wheel (against its limit) at the limit on a straight line toward r; the
  // last tick deadbeat. Step 5: slower still if the mean torque would pass a tip onset
  Eigen::Vector2d Drive(const RelayModel& m, const RelayRobot& rb, double* share) const {
    const Eigen::Vector2d e = m.C * (rb.r - rb.q_hat);
    double x = e.cwiseAbs().cwiseQuotient(rb.limit).maxCoeff() / setup_.dt_s;
    if (x == 0.0) return Eigen::Vector2d::Zero();
    const double mean = 0.5 * (e[0] + e[1]);
    const std::optional<double>& onset =
        mean > 0.0 ? m.tip_onsets.wheelie_Nm : m.tip_onsets.nose_dive_Nm;
    if (onset) x = std::max(x, std::abs(mean) / (kTipMargin * *onset * setup_.dt_s));
    *share = 1.0 / std::max(x, 1.0);
    return e / (std::max(x, 1.0) * setup_.dt_s);
  }

  ControlSetup setup_;
  model::PerRobot<RelayModel> models_;  // one per robot in a heterogeneous team
  int h_cap_;
  std::vector<RelayRobot> robots_;
};

}  // namespace

std::unique_ptr<Controller> MakeRelay(const ControlSetup& setup) {
  return std::make_unique<Relay>(setup);
}

}  // namespace tocsim::control

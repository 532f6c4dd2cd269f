#include "engine/bullet/energy_audit.h"

#include <algorithm>
#include <cmath>

#include "engine/bullet/bullet_math.h"

namespace tocsim::engine {
namespace {

/// An island whose tick gains more than this beyond the motor work (J) is re-run with
/// refine_substeps: the bound on created energy is 1e-5 J per tick; rolling ticks gain
/// ~1e-9 J per robot.
constexpr double kRefineCreated_J = 1.0e-6;
/// ... or more than this fraction of the energy its robots hold (kinetic plus potential above the
/// ground), when that is larger: the audit's own noise (solver residual, rounding of each robot's
/// energy) grows with the number of bodies and their energy, so an island of thousands of robots
/// would cross a fixed 1e-6 J on every tick without any robot gaining energy. Measured on the
/// first tick, where it is largest, with no robot gaining energy: 6e-10 of the energy held for
/// 5,000 pioneers (4.1e-5 J over 68 kJ), about 3e-10 for 400 or 5,000 burgers; this is 3 to 7
/// times that. Below 500 J held (about 37 pioneers in one island) the fixed 1e-6 J decides, as
/// it did for the whole world before.
constexpr double kRefineCreatedFraction = 2.0e-9;
/// A tick gaining more than this beyond the motor work (J) is counted in the audit's
/// created_ticks: the bound on created energy per tick.
constexpr double kCreatedReport_J = 1.0e-5;

}  // namespace

void TickAudit::Resize(std::size_t robots) {
  start_.bodies.resize(robots);
  start_.energy_J.resize(robots);
  start_.potential_J.resize(robots);
  start_.wheel_angle.resize(robots);
  start_.slip.resize(robots);
  robot_energy_.resize(robots);
}

double MultiBodyEnergy(const btMultiBody& mb, double* potential_J) {
  const int n = mb.getNumLinks();
  std::vector<btVector3> w(n + 1), v(n + 1);
  mb.compTreeLinkVelocities(w.data(), v.data());  // in each link's principal frame
  // base: kinetic about the centre of mass, potential of its height
  double kinetic = 0.5 * mb.getBaseMass() * v[0].length2();
  for (int a = 0; a < 3; ++a) kinetic += 0.5 * mb.getBaseInertia()[a] * w[0][a] * w[0][a];
  double potential = mb.getBaseMass() * kGravity_mps2 * mb.getBasePos().z();
  for (int k = 0; k < n; ++k) {
    kinetic += 0.5 * mb.getLinkMass(k) * v[k + 1].length2();
    for (int a = 0; a < 3; ++a)
      kinetic += 0.5 * mb.getLinkInertia(k)[a] * w[k + 1][a] * w[k + 1][a];
    potential += mb.getLinkMass(k) * kGravity_mps2 * mb.localPosToWorld(k, btVector3(0, 0, 0)).z();
  }
  if (potential_J != nullptr) *potential_J = potential;
  return kinetic + potential;
}

void TickAudit::Save(std::span<const int> robots, std::span<const RobotHandles> handles,
                     const std::function<Eigen::Vector2d(int)>& slip_of) {
  TickStart* out = &start_;
  for (const int i : robots) {
    const btMultiBody& mb = *handles[i].body;
    BodyState& b = out->bodies[i];
    b.X_WP = mb.getBaseWorldTransform();
    b.v = mb.getBaseVel();
    b.w = mb.getBaseOmega();
    b.q.resize(mb.getNumLinks());
    b.qd.resize(mb.getNumLinks());
    for (int k = 0; k < mb.getNumLinks(); ++k) {
      const bool moves = mb.getLink(k).m_jointType != btMultibodyLink::eFixed;
      b.q[k] = moves ? mb.getJointPos(k) : 0.0;
      b.qd[k] = moves ? mb.getJointVel(k) : 0.0;
    }
    out->energy_J[i] = MultiBodyEnergy(mb, &out->potential_J[i]);
    out->wheel_angle[i] = {mb.getJointPos(handles[i].right_link),
                           mb.getJointPos(handles[i].left_link)};
    out->slip[i] = slip_of(i);
  }
}

void TickAudit::Restore(std::span<const int> robots, std::span<const RobotHandles> handles) const {
  const TickStart& start = start_;
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  for (const int i : robots) {
    btMultiBody& mb = *handles[i].body;
    const BodyState& b = start.bodies[i];
    mb.setBaseWorldTransform(b.X_WP);
    mb.setBaseVel(b.v);
    mb.setBaseOmega(b.w);
    for (int k = 0; k < mb.getNumLinks(); ++k) {
      if (mb.getLink(k).m_jointType == btMultibodyLink::eFixed) continue;
      mb.setJointPos(k, b.q[k]);
      mb.setJointVel(k, b.qd[k]);
    }
    mb.forwardKinematics(world_to_local, local_origin);
    mb.updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }
}

double TickAudit::Created(std::span<const int> robots, std::span<const RobotHandles> handles,
                          std::span<const Eigen::Vector2d> tau, double right_sign, double left_sign,
                          double h) {
  const TickStart& start = start_;
  // motor work at the mid-step speed: over a step of h semi-implicit Euler turns the joint by
  // h w_new, while the torque's work on the discrete system (its share of 1/2 v'M v' - 1/2 v M v)
  // is tau h (w_old + w_new) / 2. Summed over a tick's steps: tau (turn - h (w_end - w_start) / 2).
  // The rest of tau times the turn, tau h (w_end - w_start) / 2, is the integrator's own term
  // (1/2 dv M dv under the motor torque): neither work done nor energy lost
  double work = 0.0, change = 0.0;  // over the island, in robot order
  for (const int i : robots) {
    const btMultiBody& mb = *handles[i].body;
    const RobotHandles& r = handles[i];
    const BodyState& b = start.bodies[i];
    const double turn_R = mb.getJointPos(r.right_link) - start.wheel_angle[i][0];
    const double turn_L = mb.getJointPos(r.left_link) - start.wheel_angle[i][1];
    const double dw_R = mb.getJointVel(r.right_link) - b.qd[r.right_link];
    const double dw_L = mb.getJointVel(r.left_link) - b.qd[r.left_link];
    const double tau_R = right_sign * tau[i][0], tau_L = left_sign * tau[i][1];
    TickEnergy& e = robot_energy_[i];
    e.integrator_J = 0.5 * h * (tau_R * dw_R + tau_L * dw_L);
    e.work_J = tau_R * turn_R + tau_L * turn_L - e.integrator_J;
    double potential = 0.0;
    e.energy_change_J = MultiBodyEnergy(mb, &potential) - start.energy_J[i];
    e.potential_change_J = potential - start.potential_J[i];
    work += e.work_J;
    change += e.energy_change_J;
  }
  return change - work;
}

double TickAudit::RefineThreshold(std::span<const int> robots) const {
  double held = 0.0;
  for (const int i : robots) held += std::abs(start_.energy_J[i]);
  return std::max(kRefineCreated_J, kRefineCreatedFraction * held);
}

void TickAudit::Finish(double t_s, model::EnergyAudit* audit) const {
  // summed over all robots in their order, whichever island and thread computed each
  TickEnergy tick;
  for (const TickEnergy& e : robot_energy_) {
    tick.integrator_J += e.integrator_J;
    tick.work_J += e.work_J;
    tick.energy_change_J += e.energy_change_J;
    tick.potential_change_J += e.potential_change_J;
  }
  const double created = tick.energy_change_J - tick.work_J;
  audit->motor_work_J += tick.work_J;
  audit->integrator_J += tick.integrator_J;
  audit->kinetic_change_J += tick.energy_change_J - tick.potential_change_J;
  audit->potential_change_J += tick.potential_change_J;
  audit->dissipated_J = audit->motor_work_J - audit->kinetic_change_J - audit->potential_change_J;
  if (created > audit->created_max_J) {
    audit->created_max_J = created;
    audit->created_max_t_s = t_s;
  }
  if (created > kCreatedReport_J) ++audit->created_ticks;
}

}  // namespace tocsim::engine

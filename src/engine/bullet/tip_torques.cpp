#include "engine/bullet/tip_torques.h"

#include <cmath>
#include <cstdio>

namespace tocsim::engine {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string Onset(const std::optional<double>& tau, const char* what) {
  if (!tau) return std::string("no caster on that side holds it, so ") + what + " at any torque";
  return what + std::string(" from ") + Fixed(*tau, 4) + " N m per wheel (closed form, README)";
}

}  // namespace

model::Anomaly ClassifyStop(const StopState& s, const TipTorques& tips, const std::string& what) {
  model::Anomaly a;
  a.pitch_deg = s.pitch_rad * kRadToDeg;
  a.roll_deg = s.roll_rad * kRadToDeg;
  a.z_m = s.z_m;
  if (!s.finite || !(std::abs(s.z_m) < kExplodedHeight_m) || !(s.speed_mps < kExplodedSpeed_mps) ||
      s.joint_speed_capped) {
    a.kind = model::AnomalyKind::kUnstable;
    const char* how = !s.finite              ? "became NaN or infinite"
                      : s.joint_speed_capped ? "ran a joint into bullet.max_joint_speed"
                                             : "exploded";
    a.detail = what + ": the rigid-body state " + how +
               ", the step diverged (nothing tipped: no robot moves kilometres or kilometres per "
               "second); "
               "lower tau_max to what the robot's motors can give, or use a smaller dt or more "
               "bullet.substeps";
    return a;
  }
  if (!s.tilted && !s.touches_anything) {
    a.kind = model::AnomalyKind::kAirborne;
    a.detail = what +
               " with no contact left: launched off the ground (a collision or a contact "
               "impulse threw it); use a smaller dt or more bullet.substeps, or a lower tau_max";
    return a;
  }
  const bool rolled = std::abs(s.roll_rad) > std::abs(s.pitch_rad);
  if (!rolled && s.pitch_rad < 0.0 && s.tau_sum_Nm > 0.0) {
    a.kind = model::AnomalyKind::kWheelie;
    a.detail = what + ": a wheelie, the drive torque lifts the nose (" +
               Onset(tips.wheelie_Nm, "it lifts") +
               "); lower tau_max below that, or move the centre of mass lower or forward. More "
               "friction or smaller steps do not help";
    return a;
  }
  if (!rolled && s.pitch_rad > 0.0 && s.tau_sum_Nm < 0.0) {
    a.kind = model::AnomalyKind::kNoseDive;
    a.detail = what + ": a nose-dive, the braking torque tips it forward (" +
               Onset(tips.nose_dive_Nm, "it tips") +
               "); lower tau_max below that, or lower the centre of mass, or add a front caster. "
               "More friction makes it worse";
    return a;
  }
  a.kind = model::AnomalyKind::kTipped;
  a.detail = what + ": tipped over " + (rolled ? "sideways" : "with no drive torque pitching it") +
             " past recovery; lower the centre of mass or widen the wheel base, and lower tau_max "
             "or turn more slowly";
  return a;
}

std::string TiltWarning(int robot, double t_s, double roll_rad, double pitch_rad,
                        const TipTorques& tips) {
  std::string w = "robot " + std::to_string(robot) +
                  " passed 5 deg of tilt at t = " + Fixed(t_s, 4) + " s (pitch " +
                  Fixed(pitch_rad * kRadToDeg, 2) + " deg, roll " + Fixed(roll_rad * kRadToDeg, 2) +
                  " deg): ";
  if (std::abs(roll_rad) > std::abs(pitch_rad)) return w + "it is rolling onto one wheel";
  if (pitch_rad > 0.0) {
    return w + "nose down, " + Onset(tips.nose_dive_Nm, "a braking torque tips it") +
           "; the paper's flat model no longer holds";
  }
  return w + "nose up, " + Onset(tips.wheelie_Nm, "a drive torque lifts it") +
         "; the paper's flat model no longer holds";
}

}  // namespace tocsim::engine

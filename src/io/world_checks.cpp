#include "io/world_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tocsim::io {
namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

}  // namespace

core::Status CheckWorldScales(const model::World& world) {
  const model::WorldSpec& s = world.spec;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const model::InitialState& r = s.robots[i];
    const std::string key = "robots[" + std::to_string(i) + "]";
    if (!(std::hypot(r.x_m, r.y_m) <= kMaxStartDistance_m)) {
      return core::BadInput(s.file, s.LineOf("robots"), key,
                            "starts at (" + Num(r.x_m) + ", " + Num(r.y_m) + ") m, farther than " +
                                Num(kMaxStartDistance_m) + " m from the origin (check spacing)");
    }
    if (!world.ParamsOf(static_cast<int>(i)).WheelSpeeds(r.v_mps, r.omega_radps).allFinite()) {
      return core::BadInput(s.file, s.LineOf("robots"), key,
                            "v " + Num(r.v_mps) + " m/s, omega " + Num(r.omega_radps) +
                                " rad/s overflow the wheel speeds");
    }
  }
  for (std::size_t k = 0; k < s.reference.size(); ++k) {
    const model::ReferenceSegment& seg = s.reference[k];
    if (!world.params.WheelSpeeds(seg.v_mps, seg.omega_radps).allFinite()) {
      return core::BadInput(s.file, 0, "reference",
                            "v " + Num(seg.v_mps) + " m/s, omega " + Num(seg.omega_radps) +
                                " rad/s overflow the wheel speeds");
    }
  }
  return core::Ok{};
}

core::Status CheckWholeTicks(double duration_s, double dt_s, const std::string& file, int line,
                             const std::string& key) {
  const double ticks = duration_s / dt_s;
  const double whole = std::round(ticks);
  // decimal inputs such as 2.0 / 0.001 land within a few ulps of a whole number
  constexpr double kRelativeSlack = 1e-9;
  if (std::abs(ticks - whole) <= kRelativeSlack * std::max(1.0, whole)) return core::Ok{};
  const double below = std::floor(ticks) * dt_s, above = std::ceil(ticks) * dt_s;
  return core::BadInput(file, line, key,
                        "duration " + Num(duration_s) + " s is " + Num(ticks) + " ticks of dt " +
                            Num(dt_s) + " s, not a whole number; the run would last " +
                            Num(whole * dt_s) + " s. Use duration " + Num(below) + " or " +
                            Num(above));
}

}  // namespace tocsim::io

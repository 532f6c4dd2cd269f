#include "control/plugin_checks.h"

#include <cmath>
#include <cstdio>

namespace tocsim::control {
namespace {

std::string Value(double v) {
  if (std::isnan(v)) return "NaN";
  return v > 0 ? "+inf" : "-inf";
}

}  // namespace

std::string TickText(double t_s, double dt_s) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "tick %lld (t = %.6g s)",
                static_cast<long long>(std::llround(t_s / dt_s)), t_s);
  return buf;
}

std::optional<BadPluginValue> CheckPluginOutput(std::span<const double> tau_flat,
                                                std::span<const double> alpha, double t_s,
                                                double dt_s) {
  for (std::size_t k = 0; k < tau_flat.size(); ++k) {
    if (!std::isfinite(tau_flat[k])) {
      return BadPluginValue{"returned " + std::string(k % 2 == 0 ? "tauR" : "tauL") + " = " +
                                Value(tau_flat[k]) + " for robot " + std::to_string(k / 2) +
                                " at " + TickText(t_s, dt_s) + " (unwritten torques are NaN)",
                            static_cast<int>(k / 2)};
    }
  }
  for (std::size_t i = 0; i < alpha.size(); ++i) {
    if (!std::isfinite(alpha[i])) {
      return BadPluginValue{"returned alpha = " + Value(alpha[i]) + " for robot " +
                                std::to_string(i) + " at " + TickText(t_s, dt_s),
                            static_cast<int>(i)};
    }
  }
  return std::nullopt;
}

}  // namespace tocsim::control

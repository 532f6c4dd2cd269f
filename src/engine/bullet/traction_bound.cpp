#include "engine/bullet/traction_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tocsim::engine {
namespace {

constexpr double kG_mps2 = 9.81;
/// Torque samples over [0, tau_max] between which the regime and tip boundaries are bisected.
constexpr int kTorqueSamples = 512;
constexpr int kBisections = 60;

/// The loads for a moment H (header): the driven wheels' and the least-loaded caster's (N).
struct Loads {
  double wheels_N = 0.0;
  double least_support_N = std::numeric_limits<double>::infinity();
};

Loads LoadsUnder(const TractionModel& m, double H) {
  const double W = m.mass.mass_kg * kG_mps2, xc = m.mass.x_m;
  Loads out;
  if (m.rear_x_m && m.front_x_m) {
    // statically indeterminate: the measured rest split, the moment onto the caster it leans to
    const double xr = *m.rear_x_m, xf = *m.front_x_m, S = W - m.rest_wheel_N;
    double nf = (W * xc - xr * S) / (xf - xr), nr = S - nf;
    out.wheels_N = m.rest_wheel_N;
    if (H >= 0.0) {
      nr += H / -xr;
      out.wheels_N -= H / -xr;
    } else {
      nf += -H / xf;
      out.wheels_N -= -H / xf;
    }
    out.least_support_N = std::min(nr, nf);
    return out;
  }
  const std::optional<double>& xk = m.rear_x_m ? m.rear_x_m : m.front_x_m;
  if (!xk) {
    out.wheels_N = W;  // no caster: nothing holds a pitching moment (the chassis balances)
    return out;
  }
  const double nk = (W * xc - H) / *xk;
  out.wheels_N = W - nk;
  out.least_support_N = nk;
  return out;
}

/// The chassis acceleration (signed) under per-wheel torque d T, T >= 0, whether the wheels roll,
/// and whether every support stays loaded.
struct Motion {
  double a_mps2 = 0.0;
  bool rolls = false;
  bool upright = false;
};

Motion Under(const TractionModel& m, int d, double T) {
  const double M = m.mass.mass_kg, R = m.r_m, zc = m.mass.z_ground_m;
  const double spin = 2.0 * m.Iw_kgm2 / R;
  // rolling: a = 2 T / (M R + 2 Iw / R), H = a (M z_c + 2 Iw / R)
  const double a_roll = d * 2.0 * T / (M * R + spin);
  const Loads roll = LoadsUnder(m, a_roll * (M * zc + spin));
  if (M * std::abs(a_roll) <= m.mu * roll.wheels_N) {
    return {a_roll, true, roll.wheels_N >= 0.0 && roll.least_support_N >= 0.0};
  }
  // slipping: F = d mu N_w, H = M a (z_c - R) + 2 d T; N_w(H) is linear on each side of H = 0,
  // so solve the fixed point on each side and keep the consistent one
  for (const double side : {1.0, -1.0}) {
    const Loads at0 = LoadsUnder(m, 0.0), at1 = LoadsUnder(m, side);
    const double A = at0.wheels_N, B = (at1.wheels_N - at0.wheels_N) * side;  // N_w = A + B H
    const double denom = 1.0 - B * (zc - R) * d * m.mu;
    if (denom <= 0.0) continue;
    const double nw = (A + 2.0 * B * d * T) / denom;
    const double a = d * m.mu * nw / M;
    const double H = M * a * (zc - R) + 2.0 * d * T;
    if (H * side < 0.0) continue;
    const Loads l = LoadsUnder(m, H);
    return {a, false, nw >= 0.0 && l.least_support_N >= 0.0};
  }
  return {0.0, false, false};
}

}  // namespace

double MaxTractionAccel(const TractionModel& m, int direction) {
  const int d = direction >= 0 ? 1 : -1;
  double best = 0.0;
  const auto consider = [&](double T) {
    const Motion mo = Under(m, d, T);
    if (mo.upright) best = std::max(best, d * mo.a_mps2);
    return mo;
  };
  // |a| and the loads are piecewise linear in T: the largest upright |a| lies at a sample or
  // where the regime or a support's load changes sign between two samples (bisected there)
  double t_prev = 0.0;
  Motion prev = consider(0.0);
  for (int k = 1; k <= kTorqueSamples; ++k) {
    const double t = m.tau_max_Nm * k / kTorqueSamples;
    const Motion now = consider(t);
    if (prev.upright != now.upright || prev.rolls != now.rolls) {
      double lo = t_prev, hi = t;
      for (int b = 0; b < kBisections; ++b) {
        const double mid = 0.5 * (lo + hi);
        const Motion mm = consider(mid);
        const bool as_prev = mm.upright == prev.upright && mm.rolls == prev.rolls;
        (as_prev ? lo : hi) = mid;
      }
    }
    t_prev = t;
    prev = now;
  }
  return best;
}

double TractionTime(const TractionModel& m, double dv_mps) {
  if (dv_mps == 0.0) return 0.0;
  const double a = MaxTractionAccel(m, dv_mps > 0.0 ? 1 : -1);
  if (!(a > 0.0)) return std::numeric_limits<double>::infinity();
  return std::abs(dv_mps) / a;
}

}  // namespace tocsim::engine

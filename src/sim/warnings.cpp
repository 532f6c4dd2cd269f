#include "sim/warnings.h"

#include <cstdio>

namespace tocsim::sim {

std::vector<model::Warning> RunWarnings(const model::RunSummary& s) {
  std::vector<model::Warning> out;
  if (s.rigid) out = s.rigid->warnings;
  // rigid bodies: a slipping wheel means the torque is above what friction transmits
  if (s.has_slip && s.slip_max_mps > kSlipWarning_mps) {
    char text[320];
    std::snprintf(text, sizeof(text),
                  "wheels slipped by up to %.3g m/s: tau_max (%.3g N m) is above what friction can "
                  "transmit, so the paper's no-slip model does not hold; lower tau_max or raise "
                  "ground.friction",
                  s.slip_max_mps, s.tau_max_Nm);
    out.push_back({"slip", text});
  }
  return out;
}

}  // namespace tocsim::sim

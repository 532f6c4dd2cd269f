#pragma once
/// \file A warning: something a run's reader should know though the run finished.

#include <string>

namespace tocsim::model {

/// One warning of a run, as summary.json's `warnings` lists it and every front end prints it
/// (`tocsim run`, `compare`, `sweep`, the Python module).
struct Warning {
  /// The class, one word: "slip" (wheels slipped: the no-slip model does not hold), "slip_at_rest"
  /// (tau_max is above what the wheels hold at rest), "tilt" (a chassis tilted past the warning
  /// angle), "robot_contact" (robots touched).
  std::string kind;
  std::string message;  ///< what happened and what to change, in a sentence or two
};

}  // namespace tocsim::model

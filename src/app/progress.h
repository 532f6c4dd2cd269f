#pragma once
/// \file Progress lines on stderr for runs that take more than a second, and a run's warnings.

#include <chrono>
#include <string>
#include <vector>

#include "model/warning.h"

namespace tocsim::app {

class Progress {
 public:
  /// `label` prefixes each line; `quiet` silences everything.
  Progress(std::string label, bool quiet);
  /// Reports the fraction done; prints at most a few times a second, and only after 1 s of wall
  /// time.
  void Update(double fraction);
  /// Ends the line if anything was printed.
  void Done();

 private:
  std::string label_;
  bool quiet_;
  bool printed_ = false;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// Prints each warning on stderr as `warning: [kind] message`, after `prefix` (a compare
/// variant's name, say) when it is not empty.
void PrintWarnings(const std::vector<model::Warning>& warnings, const std::string& prefix = "");

}  // namespace tocsim::app

#pragma once
/// \file Progress lines on stderr for runs that take more than a second.

#include <chrono>
#include <string>

namespace tocsim::run {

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

}  // namespace tocsim::run

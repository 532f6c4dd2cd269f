#include "app/progress.h"

#include <cstdio>

#include <unistd.h>

namespace tocsim::app {

Progress::Progress(std::string label, bool quiet)
    : label_(std::move(label)),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::Update(double fraction) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (elapsed < 1.0 || since < (tty_ ? 0.25 : 5.0)) return;
  last_ = now;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "%s%s %5.1f%%  %.1f s elapsed, ~%.1f s left%s", tty_ ? "\r" : "",
               label_.c_str(), 100.0 * fraction, elapsed, eta, tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
}

void Progress::Done() {
  if (printed_ && tty_ && !quiet_) std::fputc('\n', stderr);
  printed_ = false;
}

void PrintWarnings(const std::vector<model::Warning>& warnings, const std::string& prefix) {
  for (const model::Warning& w : warnings) {
    std::fprintf(stderr, "%swarning: [%s] %s\n", prefix.empty() ? "" : (prefix + ": ").c_str(),
                 w.kind.c_str(), w.message.c_str());
  }
}

}  // namespace tocsim::app

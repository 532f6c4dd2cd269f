// tocsim: velocity consensus of torque-limited diff-drive robots, on the paper's ideal model and on
// rigid bodies. main() parses the command line and runs one subcommand.
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <exception>

#include <time.h>
#include <unistd.h>

#include "app/commands.h"
#include "app/run_pipeline.h"
#include "core/staged_folder.h"
#include "model/law.h"

namespace {

// a second signal within this time counts as the same one: `timeout` and `kill 0` deliver a
// signal to the process and to its group, which is twice
constexpr std::int64_t kSecondSignalAfter_ns = 1'000'000'000;
std::atomic<std::int64_t> g_first_signal_ns{-1};

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Ctrl-C and kill: with nothing being written (loading, checking) `run` exits at once; while an
// output is being written, let the run stop at its next tick so the staging files go away; a
// second signal a second later exits at once (the next run into the folder removes the staging)
extern "C" void OnSignal(int) {
  const std::int64_t now = MonotonicNs();
  std::int64_t first = -1;
  const bool again = !g_first_signal_ns.compare_exchange_strong(first, now) &&
                     now - first >= kSecondSignalAfter_ns;
  tocsim::app::g_interrupted.store(true);
  const bool idle =
      tocsim::app::g_exit_when_idle.load() && tocsim::core::OutputsInProgress().load() == 0;
  if (again || idle) _exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tocsim: time-optimal velocity consensus of torque-limited differential-drive robots.\n"
      "Runs a world file (YAML) on the paper's ideal model or on Bullet rigid bodies, under a\n"
      "built-in law (" +
          tocsim::model::JoinNames(tocsim::model::kLaws, ", ") +
          ") or a plugin's, and writes trace.csv and summary.json.\n"
          "Units are SI throughout (m, s, rad, kg, N m).",
      "tocsim"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tocsim " TOCSIM_VERSION);
  app.footer(
      "Run `tocsim COMMAND --help` for a command's options.\n"
      "Exit codes: 0 success, 2 bad input (world, URDF, flags), 1 internal failure.");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  tocsim::app::Action action;
  tocsim::app::RegisterRun(app, &action);
  tocsim::app::RegisterCompare(app, &action);
  tocsim::app::RegisterPaper(app, &action);
  tocsim::app::RegisterPlot(app, &action);
  tocsim::app::RegisterRender(app, &action);
  tocsim::app::RegisterSweep(app, &action);
  tocsim::app::RegisterSchema(app, &action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return action ? action() : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tocsim: internal error: %s\n", e.what());
    return 1;
  }
}

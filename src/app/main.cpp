// tocsim: velocity consensus of torque-limited diff-drive robots, on the paper's ideal model and on
// rigid bodies. main() parses the command line and runs one subcommand.
#include <csignal>
#include <cstdio>
#include <exception>

#include "app/commands.h"
#include "app/run_pipeline.h"

namespace {

// Ctrl-C and kill: let the running simulation stop at its next tick so temporary files go away
extern "C" void OnSignal(int) { tocsim::app::g_interrupted.store(true); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tocsim: time-optimal velocity consensus of torque-limited differential-drive robots.\n"
      "Runs a world file (YAML) on the paper's ideal model or on Bullet rigid bodies, under the\n"
      "consensus, timeopt, timeopt-local or relay law, and writes trace.csv and summary.json.\n"
      "Units are SI throughout (m, s, rad, kg, N m).",
      "tocsim"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tocsim 0.1.0");
  app.footer("Run `tocsim COMMAND --help` for a command's options.\n"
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

// SPDX-License-Identifier: Apache-2.0
// Loads a world through the installed C++ API, with a setting, runs it in memory and prints its
// summary.json text (which must equal what `tocsim run` writes for the same world), after
// checking the trace it got back.
#include <cstdio>

#include <tocsim/tocsim.h>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: run_world WORLD.yaml TAU_MAX\n");
    return 2;
  }
  try {
    const tocsim::World world = tocsim::World::Load(argv[1], {{"tau_max", argv[2]}});
    const tocsim::RunResult run = tocsim::Run(world);
    // one trace sample per tick and the final state, every robot
    const auto& wR = run.trace.column("wR");
    if (run.trace.rows != world.ticks() + 1 ||
        wR.size() != static_cast<std::size_t>(run.trace.rows * world.n_robots())) {
      std::fprintf(stderr, "run_world: the trace has %lld samples for %lld ticks\n",
                   static_cast<long long>(run.trace.rows), static_cast<long long>(world.ticks()));
      return 1;
    }
    std::fputs(run.summary_json.c_str(), stdout);
  } catch (const tocsim::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return e.exit_code();
  }
  return 0;
}

#pragma once
// One run of a world on the Bullet engine, in process, as trace.csv bytes: the engine tests that
// check a run against itself (same world twice, one thread against several) share it.

#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "engine/bullet/bullet_engine.h"
#include "factory/factory.h"
#include "io/trace_writer.h"
#include "model/world_spec.h"
#include "sim/simulation.h"
#include "test_util.h"

namespace tocsim::engine {

/// Runs `w` on Bullet with `threads` (0: all) and returns the bytes of the trace it writes to
/// dir/name (every tick logged); "" when the engine or controller cannot be built. Fills `stats`
/// with the engine's island counters at the end when given.
inline std::string BulletTrace(const model::World& w, const testing::TempDir& dir,
                               const std::string& name, int threads = 0,
                               BulletStats* stats = nullptr) {
  auto e = factory::MakeEngine(w, "bullet", EngineOptions{.threads = threads});
  auto c = factory::MakeController(w);
  if (!e || !c) return "";
  io::TraceWriter trace(dir.path() / name, 1, w.spec.tick_count(), true, false);
  sim::SimOptions options;
  options.observers.push_back(&trace);
  auto summary = sim::Simulate(w, **e, **c, options);
  if (!summary) ADD_FAILURE() << summary.error().ToString();
  if (!trace.Commit()) ADD_FAILURE() << "trace commit";
  if (stats) {
    if (const std::optional<BulletStats> s = GetBulletStats(**e)) *stats = *s;
  }
  return testing::ReadFile(dir.path() / name);
}

}  // namespace tocsim::engine

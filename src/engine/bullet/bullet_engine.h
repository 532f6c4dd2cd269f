#pragma once
/// \file The rigid-body engine: every robot of the world as a Bullet btMultiBody (double precision)
/// on a static ground plane. No Bullet type appears here; src/engine/bullet/ is the only code that
/// includes Bullet headers (STYLE.md, modules).

#include <cstdint>
#include <memory>
#include <optional>

#include "core/diagnostic.h"
#include "engine/engine.h"
#include "model/world_spec.h"

namespace tocsim::engine {

/// Builds one btMultiBodyDynamicsWorld from `world`: a ground plane at z = 0, and per robot a
/// btMultiBody made from world.robot (links, joints, principal-axis inertias, box / cylinder /
/// sphere collision shapes, per-link friction defaulting from world.spec.ground), resting on the
/// ground at its initial pose with base and wheel velocities matching its initial (v, omega), so it
/// starts without slip. Solver settings come from world.spec.bullet.
/// Every robot the URDF reader accepts can be built: it rejects what Bullet could not model here
/// (meshes; prismatic, planar and floating joints), so model::RobotDescription cannot hold them.
/// Robots that cannot touch within the next tick are stepped in separate Bullet worlds (islands),
/// on options.threads threads; islands merge when their robots come within contact distance and
/// split again when they are well apart, so the trace does not depend on the thread count.
core::Result<std::unique_ptr<Engine>> MakeBulletEngine(const model::World& world,
                                                       const EngineOptions& options = {});

/// Bullet's solver work and the island layout so far, for benchmarks and tests (nullopt when
/// `engine` is not the Bullet engine).
struct BulletStats {
  int islands = 0;                     ///< Bullet worlds holding robots now
  int largest_island = 0;              ///< robots in the largest of them
  std::int64_t island_steps = 0;       ///< stepSimulation calls so far, over all islands
  std::int64_t solver_iterations = 0;  ///< Gauss-Seidel sweeps so far, over all islands
  int threads = 1;                     ///< threads the engine steps islands on
};
std::optional<BulletStats> GetBulletStats(const Engine& engine);

}  // namespace tocsim::engine

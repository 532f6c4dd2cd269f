#include "factory/factory.h"

#include <filesystem>

#include "control/isolated_plugin.h"
#include "control/law_table.h"
#include "control/plugin_controller.h"
#include "core/text.h"
#include "engine/bullet/bullet_engine.h"
#include "model/engine_kind.h"
#include "model/tip_onsets.h"
#include "sim/simulation.h"

namespace tocsim::factory {

core::Result<std::unique_ptr<control::Controller>> MakeController(const model::World& world) {
  const control::ResolvedGains g = control::ResolveGains(world);
  control::ControlSetup setup;
  setup.graph = &world.graph;
  setup.params = world.params;
  setup.wheel_inertia = world.spec.wheel_inertia;
  setup.tau_max_Nm = world.spec.tau_max_Nm;
  setup.dt_s = world.spec.dt_s;
  setup.gain = g.gain;
  setup.alpha_max = g.alpha_max;
  // the noise the law is told of: its own assumption, or the world's
  setup.speed_std_radps =
      world.spec.controller.assumed_speed_std_radps.value_or(world.spec.noise.speed_std_radps);
  setup.torque_std_Nm =
      world.spec.controller.assumed_torque_std_Nm.value_or(world.spec.noise.torque_std_Nm);
  setup.formation = sim::ResolveRunFormation(world);
  // the robot can pitch only where the engine simulates its support (rigid bodies)
  const bool rigid = model::FindEngine(world.spec.engine) == model::EngineKind::kBullet;
  if (rigid) {
    setup.tip_onsets = model::TipOnsets(world.robot, world.params);
    setup.body = model::WholeRobotMass(world.robot, world.robot.BaseRestHeight(world.params.r_m));
  }
  // a heterogeneous team: each robot's own model (README, "Heterogeneous teams")
  for (int i = 0; i < static_cast<int>(world.spec.variations.size()); ++i) {
    const model::RobotVariation& v = world.spec.variations[static_cast<std::size_t>(i)];
    control::RobotModel r;
    r.params = world.ParamsOf(i);
    r.tau_max_Nm = world.TauMaxOf(i);
    r.speed_scale = world.SpeedScaleOf(i);
    if (rigid) {
      const model::RobotDescription robot =
          model::ScaleRobot(world.robot, v.mass_scale, v.wheel_radius_scale);
      r.tip_onsets = model::TipOnsets(
          robot, r.params, model::RestPitch(world.robot, world.params.r_m, r.speed_scale));
      r.body = model::WholeRobotMass(robot, robot.BaseRestHeight(r.params.r_m));
    }
    setup.robots.push_back(r);
  }
  const bool plugin = !world.spec.controller.plugin_path.empty();
  const std::string world_dir = std::filesystem::path(world.spec.file).parent_path().string();
  const model::ControllerSpec& cs = world.spec.controller;
  auto c = !plugin             ? control::MakeBuiltinController(cs.law, setup)
           : cs.plugin_isolate ? control::LoadIsolatedPluginController(cs.plugin_path, world_dir,
                                                                       setup, cs.plugin_deadline_s)
                               : control::LoadPluginController(cs.plugin_path, world_dir, setup);
  if (!c) {
    core::Diagnostic d = c.error();
    d.file = world.spec.file;
    d.line = world.spec.LineOf(plugin ? "controller.plugin" : "controller.law");
    return model::Relocate(d, world.spec.overrides);
  }
  return c;
}

core::Result<std::unique_ptr<engine::Engine>> MakeEngine(const model::World& world,
                                                         const std::string& name,
                                                         const engine::EngineOptions& options) {
  const std::optional<model::EngineKind> kind = model::FindEngine(name);
  if (!kind) {
    return core::BadInput(
        "", 0, "engine",
        core::UnknownName("engine", name, "engines", model::Names(model::kEngines)));
  }
  switch (*kind) {
    case model::EngineKind::kIdeal:
      return engine::MakeIdealEngine(world, options);
    case model::EngineKind::kBullet:
      return engine::MakeBulletEngine(world, options);
  }
  return core::Internal("engine kind without a factory: " + name);
}

}  // namespace tocsim::factory

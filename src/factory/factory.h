#pragma once
/// \file The factories: the controller and the engine a world asks for. Built apart from the tick
/// loop (tocsim_sim), which sees only the Controller and Engine interfaces, so the loop links
/// neither Bullet nor the plugin loader; this target links both.

#include <memory>
#include <string>

#include "control/controller.h"
#include "core/diagnostic.h"
#include "engine/engine.h"
#include "model/world_spec.h"

namespace tocsim::factory {

/// The controller the world asks for (built-in law, or a plugin when controller.plugin is set),
/// with gains resolved. A diagnostic naming controller.law for an unknown law.
core::Result<std::unique_ptr<control::Controller>> MakeController(const model::World& world);

/// The engine by name ("ideal" or "bullet"); a diagnostic when it is unknown or fails to build.
/// `options` (threads) never change the result.
core::Result<std::unique_ptr<engine::Engine>> MakeEngine(const model::World& world,
                                                         const std::string& name,
                                                         const engine::EngineOptions& options = {});

}  // namespace tocsim::factory

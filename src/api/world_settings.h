#pragma once
/// \file Loading a world with `--set KEY=VALUE` style settings (private to src/api).

#include <string>

#include "core/diagnostic.h"
#include "model/world_spec.h"
#include "tocsim/tocsim.h"

namespace tocsim::api {

/// Reads the world at `path` with each setting written into its YAML before it is checked, so
/// every rule of the world reader applies to the new values.
core::Result<model::World> LoadWorldWithSettings(const std::string& path,
                                                 const Settings& settings);

}  // namespace tocsim::api

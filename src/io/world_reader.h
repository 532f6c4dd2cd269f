#pragma once
/// \file World YAML files to a checked model::World (yaml-cpp). Every mistake becomes
/// `file:line: error: key: what is wrong` with exit code 2.

#include <string>

#include "core/diagnostic.h"
#include "model/world_spec.h"

namespace tocsim::io {

/// Reads and checks the world YAML text; `file` is the path as given (for diagnostics and for
/// resolving the robot path). Does not read the URDF.
core::Result<model::WorldSpec> ParseWorldSpec(const std::string& yaml_text,
                                              const std::string& file);

/// Reads the world file, its URDF, derives the robot parameters and builds the graph; fails when
/// some robot cannot be reached from a pinned robot.
core::Result<model::World> LoadWorld(const std::string& path);

/// As LoadWorld, from YAML text that claims to live at `path` (tests).
core::Result<model::World> LoadWorldFromText(const std::string& yaml_text, const std::string& path);

/// Re-checks timing after command-line overrides; `flag` names what set the values.
core::Status CheckTiming(const model::WorldSpec& spec, const std::string& flag);

}  // namespace tocsim::io

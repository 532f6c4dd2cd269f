#pragma once
/// \file World YAML files to a checked model::World (yaml-cpp). Every mistake becomes
/// `file:line: error: key: what is wrong` with exit code 2.

#include <string>

#include "core/diagnostic.h"
#include "model/world_spec.h"

namespace tocsim::io {

/// Reads and checks the world YAML text; `file` is the path as given (for diagnostics and for
/// resolving the robot path). Does not read the URDF. The overrides are applied in order to the
/// parsed YAML tree before anything is checked (a later one wins); the spec's source_text is then
/// the patched tree, and a diagnostic about an overridden key names the override
/// (`--set graph.topolgy=ring: error: graph.topolgy: unknown key ...`).
core::Result<model::WorldSpec> ParseWorldSpec(const std::string& yaml_text, const std::string& file,
                                              const model::WorldOverrides& overrides = {});

/// ParseWorldSpec on the text of the file at `path`.
core::Result<model::WorldSpec> ReadWorldSpecFile(const std::string& path,
                                                 const model::WorldOverrides& overrides = {});

/// Reads the world file with the overrides applied (see ParseWorldSpec), its URDF, derives the
/// robot parameters and builds the graph; fails when some robot cannot be reached from a pinned
/// robot. Example: `LoadWorld("worlds/six_robots.yaml", {{"tau_max", "0.1"}, {"graph.pinned",
/// "[0, 2]"}})`.
core::Result<model::World> LoadWorld(const std::string& path,
                                     const model::WorldOverrides& overrides = {});

/// As LoadWorld, from YAML text that claims to live at `path` (tests).
core::Result<model::World> LoadWorldFromText(const std::string& yaml_text, const std::string& path,
                                             const model::WorldOverrides& overrides = {});

}  // namespace tocsim::io

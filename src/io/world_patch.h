#pragma once
/// \file `--set KEY=VALUE` and the command-line flags as patches on a world's YAML tree, applied
/// before the world reader sees it (yaml-cpp); private to src/io.

#include <yaml-cpp/yaml.h>

#include "core/diagnostic.h"
#include "model/world_override.h"

namespace tocsim::io {

/// Sets (or, with o.erase, removes) one dotted key (`graph.topology`, `robots[2].x`) in `root`,
/// the value read as YAML; maps on the way are created when missing. Fails, naming the override,
/// when the path is malformed, runs through a value that is not a map or past a list's end, or
/// the value is not YAML.
core::Status ApplyOverride(YAML::Node root, const model::WorldOverride& o);

}  // namespace tocsim::io

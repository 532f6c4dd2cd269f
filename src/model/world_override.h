#pragma once
/// \file A change to a world file's YAML tree before it is read: `--set KEY=VALUE`, the spelled
/// flags (`--law`, `--dt`, ...) and sweep axes are all one of these.

#include <string>
#include <utility>
#include <vector>

#include "core/diagnostic.h"

namespace tocsim::model {

/// One override. Applied to the parsed YAML before the world is validated, so every rule and
/// message of the world reader applies to the overridden value too.
struct WorldOverride {
  WorldOverride() = default;
  /// `--set key=value`: {"graph.topology", "ring"}.
  WorldOverride(std::string k, std::string v) : key(std::move(k)), value(std::move(v)) {}

  std::string key;     ///< dotted path into the world: `tau_max`, `graph.topology`, `robots[2].x`
  std::string value;   ///< YAML text: a scalar or a flow-style list or map (`[0, 2]`, `{v: 1}`)
  bool erase = false;  ///< remove the key instead of setting it (value unused)
  /// Where it came from, for diagnostics. Empty: `--set KEY=VALUE`. Otherwise it replaces the
  /// file part of an error about this key (`sweep.yaml`), with origin_line its line.
  std::string origin;
  int origin_line = 0;
  /// Non-empty: replaces the key part of an error (`--law`, `axes.tau_max[2]`).
  std::string origin_key;
  /// With origin_key: keep the world key at the head of the message (`axes.tau_max[2]: tau_max:
  /// must be positive`); off for the spelled flags, whose name says the key.
  bool world_key_in_message = false;
};

using WorldOverrides = std::vector<WorldOverride>;

/// True when diagnostic key `key` is `prefix` or lies under it (`graph.pinned[1]` under `graph`).
bool KeyIsUnder(const std::string& key, const std::string& prefix);

/// Re-locates a diagnostic about an overridden key (the last override that covers it) at the
/// override's origin; other diagnostics come back unchanged. `duration` and `dt` are checked
/// together (whole ticks, the tick cap): a diagnostic about one goes to an override of the other
/// when nothing overrides its own key.
core::Diagnostic Relocate(core::Diagnostic d, const WorldOverrides& overrides);

}  // namespace tocsim::model

#pragma once
/// \file The graph topologies of `graph.topology`: one table, which the world reader checks names
/// against and expands (io/world_reader.cpp) and the schema documents.

#include <array>
#include <optional>
#include <string_view>

#include "model/registry.h"

namespace tocsim::model {

enum class Topology { kComplete, kRing, kPath, kStar, kCustom };

struct TopologyInfo {
  Topology id;
  std::string_view name;  ///< as `graph.topology` spells it
};

inline constexpr std::array<TopologyInfo, 5> kTopologies = {{
    {Topology::kComplete, "complete"},
    {Topology::kRing, "ring"},
    {Topology::kPath, "path"},
    {Topology::kStar, "star"},
    {Topology::kCustom, "custom"},
}};

inline std::optional<Topology> FindTopology(std::string_view name) {
  const TopologyInfo* row = FindByName(kTopologies, name);
  return row ? std::optional<Topology>(row->id) : std::nullopt;
}

}  // namespace tocsim::model

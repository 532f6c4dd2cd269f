#pragma once
/// \file The engines, and the engine variants that `tocsim compare` runs and `tocsim plot`
/// overlays: one table each. The factory (factory::MakeEngine) switches over the enum.

#include <array>
#include <optional>
#include <string_view>

#include "model/registry.h"

namespace tocsim::model {

enum class EngineKind { kIdeal, kBullet };

struct EngineInfo {
  EngineKind id;
  std::string_view name;  ///< as `engine:`, --engine and summary.json spell it
};

inline constexpr std::array<EngineInfo, 2> kEngines = {{
    {EngineKind::kIdeal, "ideal"},
    {EngineKind::kBullet, "bullet"},
}};

inline std::optional<EngineKind> FindEngine(std::string_view name) {
  const EngineInfo* row = FindByName(kEngines, name);
  return row ? std::optional<EngineKind>(row->id) : std::nullopt;
}

inline std::string_view EngineName(EngineKind kind) { return RowOf(kEngines, kind).name; }

/// Whether a compare variant's model includes the wheels' spin inertia in c1.
enum class WheelInertia { kOff, kOn, kAsTheWorld };

/// One run of `tocsim compare`: the same world and law on one engine and model.
struct EngineVariant {
  std::string_view name;  ///< its run folder, and its key in compare.json and compare.csv
  EngineKind engine;
  WheelInertia wheel_inertia;
  std::string_view label;      ///< the legend of `tocsim plot`'s overlay
  std::string_view plot_dash;  ///< gnuplot dash type of the overlay
};

/// The compare variants, in the order of compare.csv's columns and the plot's layers: the ideal
/// model, the ideal model with wheel spin inertia, and Bullet (whose controller knows Iw when the
/// world says so).
inline constexpr std::array<EngineVariant, 3> kCompareVariants = {{
    {"ideal", EngineKind::kIdeal, WheelInertia::kOff, "ideal model", "2"},
    {"ideal_iw", EngineKind::kIdeal, WheelInertia::kOn, "ideal model + wheel inertia", "4"},
    {"bullet", EngineKind::kBullet, WheelInertia::kAsTheWorld, "Bullet rigid bodies", "1"},
}};

}  // namespace tocsim::model

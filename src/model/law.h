#pragma once
/// \file The built-in laws: one table (name, plot dash, overlay rank). The world file, the summary,
/// `--law`, the error messages and the plots all take their names from it; control's law table
/// (control/law_table.cpp) has one row per law here, checked when it compiles.

#include <array>
#include <optional>
#include <string_view>

#include "model/registry.h"

namespace tocsim::model {

enum class Law { kConsensus, kTimeOpt, kTimeOptLocal, kRelay };

struct LawInfo {
  Law id;
  std::string_view name;  ///< as the world file, --law and summary.json spell it
  /// gnuplot dash type of figure 8's overlay (dashed baseline, solid time-optimal); "" for the
  /// next free dash of the folder
  std::string_view plot_dash;
  /// where an overlay lists its runs (baseline first); equal ranks keep the folder's order
  int overlay_rank;
};

/// The laws (docs/ALGORITHM.md section 4). Their factories and gain rules are control's
/// (control/law_table.h), which the world reader and the plots do not link.
inline constexpr std::array<LawInfo, 4> kLaws = {{
    {Law::kConsensus, "consensus", "2", 0},
    {Law::kTimeOpt, "timeopt", "1", 1},
    {Law::kTimeOptLocal, "timeopt-local", "4", 2},
    {Law::kRelay, "relay", "", 3},
}};

/// A plugin's law in an overlay: with the last of the table's (relay), in the folder's order.
inline constexpr int kPluginOverlayRank = 3;

/// The law named `name`, or nothing (a plugin's name, a typo).
inline std::optional<Law> FindLaw(std::string_view name) {
  const LawInfo* row = FindByName(kLaws, name);
  return row ? std::optional<Law>(row->id) : std::nullopt;
}

inline std::string_view LawName(Law law) { return RowOf(kLaws, law).name; }

/// What an unknown law's message ends with: where a law that is not built in comes from.
inline constexpr std::string_view kPluginHint =
    "; or a law of your own: controller: {plugin: path/to/lib.so}";

}  // namespace tocsim::model

#pragma once
/// \file The built-in laws: one table (name, plot dash, plot order). The world file, the summary,
/// `--law`, the error messages and the plots all take their names from it; the factory
/// (control::MakeBuiltinController) switches over the enum, so a law added here and not there
/// does not compile.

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
};

/// The laws in the order an overlay lists them (baseline first): docs/ALGORITHM.md section 4.
inline constexpr std::array<LawInfo, 4> kLaws = {{
    {Law::kConsensus, "consensus", "2"},
    {Law::kTimeOpt, "timeopt", "1"},
    {Law::kTimeOptLocal, "timeopt-local", "4"},
    {Law::kRelay, "relay", ""},
}};

/// The law named `name`, or nothing (a plugin's name, a typo).
inline std::optional<Law> FindLaw(std::string_view name) {
  const LawInfo* row = FindByName(kLaws, name);
  return row ? std::optional<Law>(row->id) : std::nullopt;
}

inline std::string_view LawName(Law law) { return RowOf(kLaws, law).name; }

}  // namespace tocsim::model

#pragma once
/// \file The world file's keys as one table: path, type, range, required or default, a one-line
/// doc and, for a plain key, the member of model::WorldSpec it fills. The world reader takes from
/// it the keys allowed and required under each map, the numeric ranges it enforces (RangeOf), the
/// names a string key may take (ChoicesOf: laws, engines, topologies from their own tables), the
/// defaults of absent keys, and reads every bound key with no code of its own (a new plain key is
/// its row and its field); the README's key reference and `tocsim run --help`'s key list are
/// generated from it (`tocsim schema`).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "model/world_spec.h"

namespace tocsim::io {

/// Where a plain key's value goes: a member of a model::WorldSpec, of the key's type. An optional
/// member is set only when the file gives the key (its default is computed elsewhere).
using FieldRef = std::variant<double*, std::optional<double>*, int*, long long*, std::uint64_t*,
                              bool*, std::string*>;
/// A row's binding: the member of `spec` the key fills.
using FieldOf = FieldRef (*)(model::WorldSpec& spec);

/// One key of the world file. `path` is dotted; `[]` stands for any item of a list
/// (`robots[].x`). Map keys (`graph`) are listed too, before their children.
struct WorldKey {
  std::string_view path;
  std::string_view type;           ///< number, integer, bool, string, map, list, or alternatives
  std::string_view range;          ///< accepted values ("> 0", "1..1000", "ideal | bullet"); "" any
  bool required = false;           ///< must be present when its parent is
  std::string_view default_value;  ///< when absent ("" with required, or when there is none)
  std::string_view doc;            ///< one line, SI units
  /// The member a plain key fills (read as its type, checked against its range and choices, its
  /// default when absent); null for a key the reader reads with code of its own (maps, lists,
  /// per-robot keys, keys that depend on others).
  FieldOf field = nullptr;
};

/// One numeric bound of a key's range.
struct RangeBound {
  double value = 0.0;
  bool inclusive = true;  ///< ">=" / "<=" / an interval's end, not ">" / "<"
  std::string_view text;  ///< the number as the range writes it ("1e9")
};

/// The numeric part of a key's range text, which the world reader enforces: clauses "> 0",
/// ">= 0", "< 1", "<= 1e9" joined by ", ", or an integer interval "1..1000". Clauses that name
/// no number ("<= duration", "increasing", "a robot") are checked by the reader's own code.
struct NumericRange {
  std::optional<RangeBound> lo, hi;
  bool interval = false;  ///< written as "lo..hi"
};
NumericRange RangeOf(const WorldKey& k);

/// What an upper-bound error on the key adds in parentheses (a unit, "a fraction of the initial
/// error"); "" for none.
std::string_view RangeNote(const WorldKey& k);

/// The SI unit the key's doc names in parentheses ("N m" for tau_max, "1/s" for controller.gain,
/// "m/s" for robots[].v); "" for a key without one (a count, a fraction, a name).
std::string_view UnitOf(const WorldKey& k);

/// How the error about a name not among a key's choices words it: "unknown <one> 'x'; <many>:
/// a, b, c<note>" ("unknown topology 'torus'; topologies: complete, ...").
struct ChoiceWords {
  std::string_view path, one, many, note;
};
ChoiceWords ChoiceWordsOf(const WorldKey& k);

/// The names a key's range lists as "a | b | c" (empty when the range is not such a list).
std::vector<std::string> ChoicesOf(const WorldKey& k);

/// The row of a concrete key path (`robots[2].x` finds `robots[].x`); nullptr when none.
const WorldKey* FindWorldKey(std::string_view path);

/// True when the key's default is a value one could write in the file (so the reader uses it
/// for an absent key); false for a required key, a computed default "(...)" or none.
bool HasValueDefault(const WorldKey& k);

/// Whether the key may be written as a distribution (io/world_random.h) instead of a number.
bool IsRandomisable(const WorldKey& k);
/// The randomisable keys, comma-separated (for messages).
std::string RandomisableKeys();

/// A key's parent path and own name: "graph.pinned" -> ("graph", "pinned"), "robots[].x" ->
/// ("robots[]", "x"), "engine" -> ("", "engine").
std::pair<std::string_view, std::string_view> SplitKey(std::string_view path);

/// Every key of the world file, in the order of the README (parents before children).
const std::vector<WorldKey>& WorldKeys();

/// The names of the keys allowed directly under `parent` ("" for the top level, "graph",
/// "robots[]"), in table order. `required_only` keeps only the required ones.
std::vector<std::string> WorldChildKeys(std::string_view parent, bool required_only = false);

/// The table as a Markdown table (the README's world-key reference), ending in a newline.
std::string WorldKeysMarkdown();

/// The table as plain text for `--help` (one key a line: path, type and range, default, doc).
std::string WorldKeysText();

}  // namespace tocsim::io

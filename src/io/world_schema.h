#pragma once
/// \file The world file's keys as one table: path, type, range, required or default, and a one-line
/// doc. The world reader takes its allowed and required key lists from it; the README's key
/// reference and `tocsim run --help`'s key list are generated from it (`tocsim schema`).

#include <string>
#include <string_view>
#include <vector>

namespace tocsim::io {

/// One key of the world file. `path` is dotted; `[]` stands for any item of a list
/// (`robots[].x`). Map keys (`graph`) are listed too, before their children.
struct WorldKey {
  std::string_view path;
  std::string_view type;           ///< number, integer, bool, string, map, list, or alternatives
  std::string_view range;          ///< accepted values ("> 0", "1..1000", "ideal | bullet"); "" any
  bool required = false;           ///< must be present when its parent is
  std::string_view default_value;  ///< when absent ("" with required, or when there is none)
  std::string_view doc;            ///< one line, SI units
};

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

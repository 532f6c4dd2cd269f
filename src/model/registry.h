#pragma once
/// \file Lookups shared by the name tables (model/law.h, model/engine_kind.h, model/topology.h):
/// each table is an array of rows with an enum `id` and its `name`, declared once, so a name is
/// spelled in one place and every list of valid names is generated from it.

#include <string>
#include <string_view>
#include <vector>

namespace tocsim::model {

/// The row of `table` whose name is `name`, or nullptr.
template <class Table>
const typename Table::value_type* FindByName(const Table& table, std::string_view name) {
  for (const auto& row : table) {
    if (row.name == name) return &row;
  }
  return nullptr;
}

/// The row of `table` for `id`; every enum value has a row (the tables list them all).
template <class Table, class Id>
const typename Table::value_type& RowOf(const Table& table, Id id) {
  for (const auto& row : table) {
    if (row.id == id) return row;
  }
  return table.front();
}

/// The names of `table` in order.
template <class Table>
std::vector<std::string> Names(const Table& table) {
  std::vector<std::string> out;
  for (const auto& row : table) out.emplace_back(row.name);
  return out;
}

/// The names of `table` in order, joined by `separator`: "ideal, bullet", "ideal | bullet".
template <class Table>
std::string JoinNames(const Table& table, std::string_view separator) {
  std::string out;
  for (const auto& row : table) {
    if (!out.empty()) out += separator;
    out += row.name;
  }
  return out;
}

}  // namespace tocsim::model

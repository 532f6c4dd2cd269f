#include "io/trace_reader.h"

#include <charconv>
#include <fstream>
#include <string_view>

#include "core/check.h"
#include "io/trace_h5.h"
#include "model/trace_column.h"

namespace tocsim::io {
namespace {

// splits one CSV line at commas (trace files hold numbers only: no quoting)
std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// the whole field must be one number; from_chars accepts inf and nan but not a leading '+'
bool ParseNumber(std::string_view s, double* out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto res = std::from_chars(s.data(), s.data() + s.size(), *out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

}  // namespace

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const int i = Find(name);
  TOCSIM_CHECK(i >= 0);
  return columns_[static_cast<std::size_t>(i)];
}

int CsvTable::line_of_row(std::size_t row) const {
  if (from_hdf5_) return 0;
  TOCSIM_CHECK(row < lines_.size());
  return lines_[row];
}

int CsvTable::Find(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

core::Result<CsvTable> ReadNumericCsv(const std::filesystem::path& path,
                                      const std::vector<std::string>& required) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::BadInput(file, 0, "", "cannot open the file for reading");

  CsvTable table;
  table.file_ = file;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = Trim(line);
    if (text.empty()) continue;
    const std::vector<std::string_view> fields = SplitFields(text);

    // the header: unique, non-empty names
    if (!have_header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name(Trim(fields[i]));
        if (name.empty()) {
          return core::BadInput(file, line_no, "",
                                "header field " + std::to_string(i + 1) + " is empty");
        }
        if (table.Find(name) >= 0) {
          return core::BadInput(file, line_no, "", "header names column " + name + " twice");
        }
        table.names_.push_back(name);
      }
      table.columns_.resize(table.names_.size());
      have_header = true;
      continue;
    }

    // a data row: as many numbers as the header has names
    if (fields.size() != table.names_.size()) {
      return core::BadInput(file, line_no, "",
                            "row has " + std::to_string(fields.size()) +
                                " fields, the header has " + std::to_string(table.names_.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string_view field = Trim(fields[i]);
      double value = 0;
      if (!ParseNumber(field, &value)) {
        // built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string here
        std::string message = "\"";
        message.append(field);
        message += "\" is not a number";
        return core::BadInput(file, line_no, "column " + table.names_[i], std::move(message));
      }
      table.columns_[i].push_back(value);
    }
    table.lines_.push_back(line_no);
    ++table.rows_;
  }
  if (in.bad()) return core::Internal("cannot read " + file + ": I/O error");
  if (!have_header) return core::BadInput(file, 0, "", "the file is empty (no header row)");
  for (const std::string& name : required) {
    if (!table.has(name)) {
      return core::BadInput(file, 1, "", "the header has no column " + name);
    }
  }
  return table;
}

const std::vector<std::string>& TraceRequiredColumns() {
  static const std::vector<std::string> kColumns = [] {
    std::vector<std::string> names;
    for (const model::TraceColumnInfo& c : model::kTraceColumns) {
      if (c.required) names.emplace_back(c.name);
    }
    return names;
  }();
  return kColumns;
}

core::Result<CsvTable> ReadTrace(const std::filesystem::path& path) {
  if (path.extension() == ".h5") return ReadTraceH5(path);
  return ReadNumericCsv(path, TraceRequiredColumns());
}

}  // namespace tocsim::io

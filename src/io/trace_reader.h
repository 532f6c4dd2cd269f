#pragma once
/// \file Reads a numeric CSV file with a header row (such as trace.csv) into columns by name.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/diagnostic.h"

namespace tocsim::io {

/// A numeric table read from CSV: one column of doubles per header name, all of equal length.
/// Read-only once built; ReadNumericCsv is the only way to make one.
class CsvTable {
 public:
  /// The header names, in file order.
  const std::vector<std::string>& names() const { return names_; }
  /// Number of data rows (the header excluded).
  std::size_t rows() const { return rows_; }
  /// Whether a column of this name exists.
  bool has(const std::string& name) const { return Find(name) >= 0; }
  /// The column named `name`. Precondition: has(name) (checked, aborts otherwise).
  const std::vector<double>& column(const std::string& name) const;
  /// The file the table was read from, as the caller gave it (for diagnostics).
  const std::string& file() const { return file_; }
  /// The 1-based file line of data row `row` (blank lines skipped), for diagnostics; 0 for a
  /// table read from trace.h5.
  int line_of_row(std::size_t row) const;

 private:
  friend core::Result<CsvTable> ReadNumericCsv(const std::filesystem::path&,
                                               const std::vector<std::string>&);
  friend core::Result<CsvTable> ReadTraceH5(const std::filesystem::path&);
  int Find(const std::string& name) const;

  std::string file_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::vector<int> lines_;
  std::size_t rows_ = 0;
  bool from_hdf5_ = false;  // read from trace.h5: rows have no lines
};

/// Reads `path`: a header row of unique, non-empty names, then rows of exactly as many numeric
/// fields (decimal numbers, `inf`, `-inf`, `nan`); blank lines and a trailing `\r` are ignored.
/// Every name in `required` must appear in the header. On failure a bad-input diagnostic names the
/// file, the line and the column, e.g. `run/trace.csv:12: error: column wR: "abc" is not a number`.
core::Result<CsvTable> ReadNumericCsv(const std::filesystem::path& path,
                                      const std::vector<std::string>& required = {});

/// The trace.csv columns every trace has (see TraceHeader in trace_writer.h).
const std::vector<std::string>& TraceRequiredColumns();

/// Reads a trace written by `tocsim run`, trace.csv or (a path ending in .h5) trace.h5
/// (io/trace_h5.h); checks the required trace columns. io::TraceIn(dir) names a run folder's.
core::Result<CsvTable> ReadTrace(const std::filesystem::path& path);

}  // namespace tocsim::io

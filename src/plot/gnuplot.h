#pragma once
/// \file Private to src/plot: gnuplot scripts, their data files, and running gnuplot on them.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/diagnostic.h"
#include "plot/plot.h"

namespace tocsim::plot {

/// One PNG to make: `<out>/<name>.png` from `<out>/gnuplot/<name>.gp` and its data files.
struct Figure {
  std::string name;  ///< file stem, [a-z0-9_]
  std::string body;  ///< the script after the terminal and output lines; data paths are bare names
  std::vector<std::pair<std::string, std::string>> data_files;  ///< (file name, contents)
};

/// A double-quoted gnuplot string literal of `text` (backslash and quote escaped).
std::string Quote(const std::string& text);

/// The shortest decimal that reads back as `value` (deterministic; "NaN" for not-a-number).
std::string Num(double value);

/// Where gnuplot is: `program` itself when it holds a '/', else the first executable on PATH.
/// Internal error naming the Debian package gnuplot-nox when it cannot be found.
core::Result<std::filesystem::path> FindGnuplot(const std::string& program);

/// Writes the script and data into `out_dir/gnuplot/`, runs gnuplot there to a temporary PNG in
/// `out_dir`, checks the PNG is not empty and renames it to `out_dir/<name>.png`.
core::Result<std::filesystem::path> Render(const Figure& figure,
                                           const std::filesystem::path& out_dir,
                                           const PlotOptions& options);

}  // namespace tocsim::plot

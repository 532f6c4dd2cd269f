#pragma once
/// \file PNG plots of runs with gnuplot: the paper's figures 6 to 11 from trace.csv and
/// summary.json. The only code that runs gnuplot. Every PNG appears whole or not at all (temporary
/// name, rename); the gnuplot script and data behind each PNG are kept in `<out>/gnuplot/` so it
/// can be re-made.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/diagnostic.h"

namespace tocsim::plot {

/// Picture size and the gnuplot program to run.
struct PlotOptions {
  int width_px = 1000;              ///< PNG width (pixels), 100..10000
  int height_px = 600;              ///< PNG height (pixels), 100..10000
  std::string gnuplot = "gnuplot";  ///< program name looked up on PATH, or a path
  /// Plot time series only up to this simulated time (s); all of the run when unset.
  std::optional<double> t_max_s;
};

/// What a folder given to `tocsim plot` holds.
enum class FolderKind {
  kRun,      ///< trace.csv + summary.json
  kLaws,     ///< subfolders that are runs of one world under different laws (figure 8)
  kCompare,  ///< subfolders ideal/, bullet/ (and ideal_iw/) from `tocsim compare`
};

/// Classifies `dir`. Bad input (exit 2) naming the folder when it is missing or holds no trace.csv
/// and no run subfolders.
core::Result<FolderKind> ClassifyFolder(const std::filesystem::path& dir);

/// Writes every plot for `dir` into `out_dir` (created if missing) and returns the PNG paths in
/// the order written. A run folder gets wheel_speeds.png, wheel_accelerations.png, torques.png,
/// error.png (and slip.png for rigid-body runs; formation_error.png and formation_paths.png for
/// runs with a formation, ALGORITHM.md section 9); a laws folder gets laws_wheels.png and
/// laws_error.png plus each run's plots under `out_dir/<subfolder>/`; a compare folder gets
/// compare_wheels.png and compare_error.png plus each run's plots. Fails with bad input (exit 2)
/// on a missing or malformed trace or summary, and with an internal error (exit 1) naming the
/// Debian package gnuplot-nox when gnuplot is missing, or with gnuplot's message when it fails.
core::Result<std::vector<std::filesystem::path>> PlotFolder(const std::filesystem::path& dir,
                                                            const std::filesystem::path& out_dir,
                                                            const PlotOptions& options);

/// One bar of a convergence-time chart (figures 10 and 11).
struct BarRow {
  std::string group;  ///< x-axis group, such as "6 robots" or "complete"
  std::string law;    ///< consensus | timeopt | timeopt-local (any label; one colour per law)
  std::optional<double> convergence_time_s;  ///< t_c (s); none when the run did not converge
  double lower_bound_s = 0;                  ///< T* of the group's world (s)
};

/// Titles of a bar chart.
struct BarChartLabels {
  std::string title;    ///< e.g. "Convergence time vs number of robots"
  std::string x_label;  ///< e.g. "team size"
};

/// Draws a clustered bar chart of convergence time per group and law, groups and laws in order of
/// first appearance, with each bar's T* drawn as a black line across it and "n.c." on runs that
/// did not converge. Writes `png_path` atomically, and the script and data to
/// `png_path.parent_path()/gnuplot/`. Precondition: `rows` is not empty. Errors as PlotFolder.
core::Result<std::filesystem::path> WriteBarChart(const std::vector<BarRow>& rows,
                                                  const BarChartLabels& labels,
                                                  const std::filesystem::path& png_path,
                                                  const PlotOptions& options);

/// One point of a line with error bars: y over a group of runs and its confidence half-width.
struct ErrorBarPoint {
  double x = 0;
  double y = 0;
  std::optional<double> half_width;  ///< none: no bar (a single run)
};

/// One line of an error-bar plot.
struct ErrorBarSeries {
  std::string label;
  std::vector<ErrorBarPoint> points;  ///< drawn in order
  /// a bound (T*, the relay bound, t_c / T* = 1): a dashed line without points or bars, in the
  /// colour of series `colour_of` (-1: black)
  bool bound = false;
  int colour_of = -1;
};

/// Titles and axes of an error-bar or band plot.
struct LinePlotLabels {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;  ///< a quantity spanning decades
  bool log_y = false;
};

/// One line of a band plot: a mean over seeds against time with its 95 % interval.
struct BandSeries {
  std::string label;
  std::vector<double> t, mean, lo, hi;  ///< same length; lo <= mean <= hi
};

/// Draws each series as its mean line over a translucent band lo..hi, one colour per series (a
/// sweep's E(t)/E0 across seeds, one per point). Writes `png_path` atomically, and the script and
/// data to `png_path.parent_path()/gnuplot/`. Precondition: some series has samples.
core::Result<std::filesystem::path> WriteBandPlot(const std::vector<BandSeries>& series,
                                                  const LinePlotLabels& labels,
                                                  const std::filesystem::path& png_path,
                                                  const PlotOptions& options);

/// E(t)/E0 of the run folder `dir` (its trace and summary.json; ALGORITHM.md section 5): the
/// logged times and the relative error at each. Bad input when the folder has no trace.
core::Result<std::pair<std::vector<double>, std::vector<double>>> RelativeError(
    const std::filesystem::path& dir);

/// Draws lines with points and error bars, one colour per series (a sweep's convergence time
/// against one axis, one line per value of the other axes). Writes `png_path` atomically, and
/// the script and data to `png_path.parent_path()/gnuplot/`. Precondition: some series has a
/// point. Errors as PlotFolder.
core::Result<std::filesystem::path> WriteErrorBarPlot(const std::vector<ErrorBarSeries>& series,
                                                      const LinePlotLabels& labels,
                                                      const std::filesystem::path& png_path,
                                                      const PlotOptions& options);

}  // namespace tocsim::plot

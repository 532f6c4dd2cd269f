#pragma once
/// \file The paper job's manifest (`worlds/paper/paper.yaml`): which sweeps to run and what
/// `renders/paper/results.md` says about their runs: text, tables of run metrics, the paper's
/// claims with the paper's numbers next to ours, and plots. All the study's facts live in the
/// manifest and its sweep files; `tocsim paper` only runs and renders them.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/diagnostic.h"
#include "io/sweep_reader.h"

namespace tocsim::io {

/// A selection of runs: axis name -> value (a world axis also takes the world's `name:`).
using PaperWhere = std::vector<std::pair<std::string, std::string>>;

/// One number from the runs: a statistic of a metric over the selected runs, optionally divided
/// by the same statistic of another selection (`over`) or by another metric of the same run
/// (`per`), scaled and formatted.
struct PaperCell {
  std::string metric;  ///< an io::SummaryNumberPaths() path; empty for `count` and `converged`
  std::string stat =
      "value";       ///< value (exactly one run), mean, ci, min, max, sum, count, converged
  PaperWhere where;  ///< narrows (or replaces, key by key) the row's selection
  std::optional<PaperWhere> over;
  std::string per;  ///< a metric of the same run to divide by
  double scale = 1.0;
  std::string format = "%.4g";  ///< printf format with one %f, %e or %g
  std::string none = "-";       ///< shown when there is no value (not converged, no run)
  std::string check;            ///< "< 2": the value must satisfy this for the claim to hold
  int line = 0;
};

/// A table: one row per combination of `rows` axes in run order, one column per cell.
struct PaperTable {
  std::string sweep;
  PaperWhere where;
  std::vector<std::string> rows;  ///< axis names; a world axis shows the world's name
  std::vector<std::pair<std::string, PaperCell>> columns;  ///< heading, cell
  int line = 0;
};

/// One of the paper's claims: its text and number, and what we measure against it.
struct PaperClaim {
  std::string figure, claim, paper, note, sweep;
  struct Measure {
    std::string what, paper;
    PaperCell cell;
  };
  std::vector<Measure> measures;
  int line = 0;
};

/// Overlay plots of some runs, one line per value of axis `by` (`tocsim plot` of a laws or
/// compare folder).
struct PaperOverlay {
  std::string name, sweep, by;
  PaperWhere where;
  std::optional<double> t_max_s;
  int line = 0;
};

/// A bar chart of t_c (T* marked): groups = values of `group_by` (world names, in `groups`
/// order with their labels), one bar per value of `series`.
struct PaperBars {
  std::string file, sweep, title, x_label, group_by, series;
  PaperWhere where;
  std::vector<std::pair<std::string, std::string>> groups;  ///< value, label
  int line = 0;
};

struct PaperSection {
  enum class Kind { kText, kTable, kClaim, kPlots };
  Kind kind = Kind::kText;
  std::string text;  ///< kText: markdown; `{metric}` is the metric's values over the facts sweep
  PaperTable table;
  PaperClaim claim;
  std::vector<PaperOverlay> overlays;
  std::vector<PaperBars> bars;
  int line = 0;
};

/// A sweep of the manifest and what the renderer needs to select its runs.
struct PaperSweep {
  std::string file;  ///< as resolved against the manifest's folder
  SweepSpec spec;
  std::vector<std::pair<std::string, std::string>> world_names;  ///< world axis value -> name:
};

struct PaperManifest {
  std::string file;
  std::string title;
  std::string facts;  ///< the sweep whose runs fill `{metric}` in text
  std::vector<PaperSweep> sweeps;
  std::vector<PaperSection> sections;

  const PaperSweep* sweep(const std::string& name) const;
};

/// Reads and checks the manifest and its sweep files: `paper.yaml:12: error: sections[3].claim.
/// measures[1].where.law: 'timeop' is not a value of axis law (did you mean 'timeopt'?)`, exit 2,
/// for unknown keys (did-you-mean), unknown sweeps, axes, values, metrics, bad formats and checks.
/// Reads each world file of a world axis for its name; does not run or validate the points.
core::Result<PaperManifest> ReadPaperManifest(const std::string& path);

}  // namespace tocsim::io

#pragma once
/// \file renders/paper/results.md from a paper manifest (io/paper_manifest.h) and the run folders
/// of its sweeps: the runs as data, selections of them, and the markdown.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "io/paper_manifest.h"

namespace tocsim::app {

/// One run of a sweep: its axis values and the numbers of its summary.json.
struct PaperRun {
  std::vector<std::string> values;        ///< per axis of the sweep
  std::string world_name;                 ///< the world's `name:`
  std::filesystem::path folder;           ///< DIR/runs/NNNN
  bool ok = false;                        ///< summary.json read
  std::map<std::string, double> metrics;  ///< io::SummaryNumberPaths() present and not null
};

/// The runs of every sweep of a manifest, by sweep name.
struct PaperData {
  std::map<std::string, std::vector<PaperRun>> runs;
  std::map<std::string, std::filesystem::path> dirs;  ///< the sweep folders
};

/// Reads the run folders of each sweep under `runs_root/<sweep name>/`. Missing or failed runs are
/// rows without numbers.
PaperData LoadPaperData(const io::PaperManifest& manifest, const std::filesystem::path& runs_root);

/// The runs of `sweep` that match every (axis, value) of `where` (a world axis matches the file as
/// written or the world's name), in run order.
std::vector<const PaperRun*> SelectRuns(const io::PaperManifest& manifest, const PaperData& data,
                                        const std::string& sweep, const io::PaperWhere& where);

/// A cell's number over the runs `base` selects (the cell's own `where` replaces keys of `base`);
/// none when a run or metric is missing.
std::optional<double> CellValue(const io::PaperManifest& manifest, const PaperData& data,
                                const std::string& sweep, const io::PaperWhere& base,
                                const io::PaperCell& cell);

/// What the plots sections link to, relative to the results.md folder.
struct PaperPictures {
  std::vector<std::string> links;   ///< every PNG, in the order made
  std::vector<std::string> embeds;  ///< the bar charts, shown inline
  bool skipped = false;             ///< --no-plots
};

/// The whole results.md.
std::string RenderResults(const io::PaperManifest& manifest, const PaperData& data,
                          const PaperPictures& pictures);

}  // namespace tocsim::app

#pragma once
/// \file The run folder, declared once: the names of the files `tocsim run`, `compare` and `sweep`
/// write, the fields of summary.json (each with its type, unit, meaning and the engines that write
/// it: the table `tocsim schema --summary` and the README print), the one writer of summary.json
/// and the one reader every consumer (plot, render, the sweep, the paper job, the API) uses.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/diagnostic.h"
#include "model/run_summary.h"
#include "model/warning.h"
#include "model/world_spec.h"

namespace tocsim::io {

/// The files of a run folder.
inline constexpr std::string_view kTraceFile = "trace.csv";
/// The trace as HDF5 (`output.trace: hdf5`; io/trace_h5.h), instead of trace.csv.
inline constexpr std::string_view kTraceH5File = "trace.h5";
inline constexpr std::string_view kSummaryFile = "summary.json";
inline constexpr std::string_view kWorldFile = "world.yaml";
inline constexpr std::string_view kRobotFile = "robot.urdf";
inline constexpr std::string_view kProfileFile = "profile.json";
/// The robot's visual mesh files, copied beside robot.urdf (which names them there), so the folder
/// renders and views wherever it is moved. Only for a robot with meshes.
inline constexpr std::string_view kMeshDir = "meshes";
/// A sweep's run that failed: the message, one line (the folder then has no complete summary).
inline constexpr std::string_view kErrorFile = "error.txt";

/// The files of a compare folder (beside one run folder per engine variant).
inline constexpr std::string_view kCompareJsonFile = "compare.json";
inline constexpr std::string_view kCompareCsvFile = "compare.csv";

/// The files of a sweep folder.
inline constexpr std::string_view kSweepSpecFile = "sweep.json";
inline constexpr std::string_view kSweepCsvFile = "sweep.csv";
inline constexpr std::string_view kSweepTimingFile = "timing.csv";
inline constexpr std::string_view kSweepReportFile = "sweep.md";
inline constexpr std::string_view kSweepRunsDir = "runs";
/// A copy of each base world (`0.yaml`, one per value of a world axis), so a gather of a sweep
/// folder copied off the machine that ran it can check its runs without the world files.
inline constexpr std::string_view kSweepWorldsDir = "worlds";
/// A sweep run's wall time (timing, so kept out of summary.json), beside its run folder's files.
inline constexpr std::string_view kSweepRunTimingFile = "timing.json";

/// The files a run owns: a later run into the same folder replaces every one of them, also those it
/// does not write itself (an old profile.json does not survive a run without --profile); anything
/// else in the folder (a video, plots) is carried over.
const std::vector<std::string>& RunOwnedFiles();

/// A path to `name` inside `dir` (the names above are string_views).
inline std::filesystem::path In(const std::filesystem::path& dir, std::string_view name) {
  return dir / std::filesystem::path(name);
}

/// The trace of run folder `dir`: trace.csv when it is there, else trace.h5 when that is there,
/// else (no trace) the trace.csv path, which a reader then names in its error.
std::filesystem::path TraceIn(const std::filesystem::path& dir);

/// Whether run folder `dir` holds a trace (trace.csv or trace.h5).
bool HasTrace(const std::filesystem::path& dir);

/// One field of summary.json, as `tocsim schema --summary` prints it.
struct SummaryField {
  std::string_view path;     ///< dotted: "params.m", "energy.motor_work_J"
  std::string_view type;     ///< "number", "number or null", "integer", "string", "list", ...
  std::string_view unit;     ///< SI unit, "" when dimensionless or not a number
  std::string_view engines;  ///< who writes it: "all", "bullet", "formation", ...
  std::string_view meaning;
};

/// Every field of summary.json, in the order the file has them.
const std::vector<SummaryField>& SummaryFields();

/// The field at `path`, or null when summary.json has no such field.
const SummaryField* FindSummaryField(std::string_view path);

/// The dotted paths of the numeric scalar fields: what the paper manifest and the sweep can read.
const std::vector<std::string>& SummaryNumberPaths();

/// The field table as a Markdown table (the README's output section; `tocsim schema --summary`).
std::string SummaryFieldsMarkdown();

/// summary.json's text for a finished or stopped run: every field of SummaryFields() that applies.
std::string SummaryJson(const model::RunSummary& summary, const model::World& world);

/// profile.json: the tick loop's wall time by phase (model::ProfileRows: seconds and share of the
/// loop's wall time), with the world, engine, law and tick count. Timing, so it differs between
/// runs; written only when asked (`tocsim run --profile`), never part of summary.json.
std::string ProfileJson(const model::RunSummary& summary);

/// The run folder's world.yaml: the world that ran, pointing at the copied robot.urdf.
core::Result<std::string> RunFolderWorldYaml(const model::World& world);

/// Writes summary.json and the trace's companions: a copy of the robot URDF as robot.urdf and the
/// world text as world.yaml, so a run folder needs nothing else to render or to run again.
core::Status WriteRunFolder(const std::filesystem::path& dir, const model::RunSummary& summary,
                            const model::World& world);

/// summary.json read back. Every accessor takes a path of SummaryFields() (an undeclared path is a
/// programming error, checked); a field that is absent or null reads as std::nullopt.
class Summary {
 public:
  /// Reads `dir`/summary.json. A missing file, or a file that is not a JSON object, is bad input
  /// naming the file.
  static core::Result<Summary> Read(const std::filesystem::path& dir);
  /// Parses summary.json text (`file` names it in errors).
  static core::Result<Summary> Parse(const std::string& text, const std::string& file);

  /// The number at `path` ("inf" and "-inf", JSON's spelling of infinity here, read as infinities).
  std::optional<double> Number(std::string_view path) const;
  /// The number at `path`, or bad input naming the file and the field.
  core::Result<double> RequireNumber(std::string_view path) const;
  /// A whole number >= 0 exactly as written (a seed may exceed what a double holds).
  std::optional<std::uint64_t> Unsigned(std::string_view path) const;
  std::optional<std::string> Text(std::string_view path) const;
  core::Result<std::string> RequireText(std::string_view path) const;
  /// A list of numbers; an absent field is an empty list, an entry that is not a number is an
  /// error.
  core::Result<std::vector<double>> Numbers(std::string_view path) const;
  /// A list of strings; an absent field is an empty list.
  core::Result<std::vector<std::string>> Texts(std::string_view path) const;
  /// A list of pairs of numbers ([[a, b], ...]): graph edges, formation offsets.
  core::Result<std::vector<std::array<double, 2>>> Pairs(std::string_view path) const;
  /// A list of objects with numeric fields `keys` ([{t, wR, wL}, ...]), each as its values in
  /// order.
  core::Result<std::vector<std::vector<double>>> Rows(std::string_view path,
                                                      const std::vector<std::string>& keys) const;
  /// The `warnings` list (kind, message); an old summary's list of plain strings reads as warnings
  /// of kind "warning".
  std::vector<model::Warning> Warnings() const;
  /// The field is present and not null.
  bool Has(std::string_view path) const;
  /// The field is present, null or not (a complete summary has every field that applies).
  bool Present(std::string_view path) const;

  const std::string& file() const { return file_; }
  /// The file's text, as read.
  const std::string& text() const;

 private:
  struct Document;
  Summary(std::shared_ptr<const Document> doc, std::string file)
      : doc_(std::move(doc)), file_(std::move(file)) {}
  std::shared_ptr<const Document> doc_;
  std::string file_;
};

}  // namespace tocsim::io

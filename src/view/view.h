#pragma once
/// \file `tocsim view`: one self-contained HTML page (no server, no network) for a run folder, a
/// compare folder or a sweep folder. The page embeds the folder's data (decimated to a display
/// rate, base64 of little-endian Float64 / Float32 arrays in a JSON script block) and the viewer's
/// JavaScript (three.js and uPlot, bundled by esbuild at build time, embedded in the binary).

#include <filesystem>
#include <optional>
#include <string>

#include "core/diagnostic.h"

namespace tocsim::view {

/// What a folder holds, judged by its files: summary.json and trace.csv (a run), compare.json
/// (`tocsim compare`), sweep.csv (`tocsim sweep`).
enum class FolderKind { kRun, kCompare, kSweep };

/// The folder's kind; bad input naming the folder when it is none of the three.
core::Result<FolderKind> DetectFolder(const std::filesystem::path& dir);

struct PageOptions {
  /// Samples per simulated second kept in the page; none: 60, raised so that a short run keeps
  /// at least 1000 samples (never more than the trace logged).
  std::optional<double> fps;
  /// Largest page size in MB (10^6 bytes); a page that would be larger is refused (bad input)
  /// with the --fps that would fit.
  double max_mb = 64.0;
};

/// What was written.
struct PageReport {
  std::filesystem::path path;
  std::size_t bytes = 0;
  std::size_t samples = 0;  ///< time samples of the (primary) run; 0 for a sweep
  double sample_dt_s = 0;   ///< simulated time between two samples
};

/// Writes the page for `dir` to `out` (whole or not at all). Bad input, naming the file and what
/// is wrong, on a folder that is not a complete run, compare or sweep folder, or on a page over
/// the size budget; nothing is written then.
core::Result<PageReport> WritePage(const std::filesystem::path& dir,
                                   const std::filesystem::path& out, const PageOptions& options);

/// Whether this binary carries the viewer's JavaScript (node and npm were found when it was
/// configured); WritePage fails with an internal error saying so when it does not.
bool HasBundle();

}  // namespace tocsim::view

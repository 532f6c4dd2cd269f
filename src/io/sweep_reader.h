#pragma once
/// \file Sweep files (YAML): a base world and axes of world keys whose cartesian product, times
/// the noise seeds, is the list of runs of a study. Also the resolved sweep (`DIR/sweep.json`)
/// that tells a task which point its run is.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "model/world_override.h"

namespace tocsim::io {

/// The largest sweep accepted (runs, seeds included).
constexpr std::uint64_t kMaxSweepRuns = 1000000;
/// The longest sweep name (bytes): it is a folder name, and most filesystems stop at 255.
constexpr std::size_t kMaxSweepNameBytes = 200;

/// One world key that a named variant sets.
struct SweepSetting {
  std::string key;    ///< dotted world key, as in `--set`
  std::string value;  ///< YAML text
  int line = 0;       ///< its line in the sweep file
};

/// One axis. Three kinds, all varied the same way (cartesian product, the last axis fastest):
/// - a world key (`tau_max: [0.02, 0.05]`): each value sets that key;
/// - named variants (`law: {saturated-linear: {controller.law: consensus, controller.gain:
/// auto}}`):
///   each value is a name that sets several keys together;
/// - the worlds (`world: [a.yaml, b.yaml]` at the top of the file): always the first axis, each
///   value a base world file.
struct SweepAxis {
  enum class Kind { kKey, kVariants, kWorld };
  std::string key;                  ///< dotted world key; the variant axis's name; `world`
  std::vector<std::string> values;  ///< YAML text; the variant names; the world files as written
  std::vector<int> lines;           ///< line of each value in the sweep file (0 when unknown)
  Kind kind = Kind::kKey;
  std::vector<std::vector<SweepSetting>> settings;  ///< kVariants: per value, the keys it sets
  std::vector<std::string> paths;                   ///< kWorld: per value, the resolved world file
};

/// `extend:` a run that has not converged by its duration is run again `factor` times longer, up
/// to `max_duration_s`; its run folder keeps the last attempt.
struct SweepExtend {
  double factor = 0.0;          ///< > 1; 0: no extension
  double max_duration_s = 0.0;  ///< the cap (s)
  int line = 0;
  bool enabled() const { return factor > 0.0; }
};

/// The most attempts `extend` may give one run; a sweep whose chain is longer is refused up front
/// (a factor of 1.0000000000000002 would otherwise grow a chain of ~1e16 durations).
constexpr std::uint64_t kMaxExtendAttempts = 64;

/// How many durations DurationChain(duration_s, extend) would hold without the kMaxExtendAttempts
/// cap, computed without building it (saturates at UINT64_MAX).
std::uint64_t AttemptCount(double duration_s, const SweepExtend& extend);

/// The durations a run of base duration `duration_s` may be run for under `extend`, shortest
/// first: d, min(cap, f d), ... up to the cap; just {d} without extension or when d >= cap. Never
/// longer than kMaxExtendAttempts.
std::vector<double> DurationChain(double duration_s, const SweepExtend& extend);

/// A checked sweep file.
struct SweepSpec {
  std::string file;   ///< the sweep file as given (for diagnostics)
  std::string name;   ///< `name:`, default the file name without .yaml
  std::string world;  ///< the base world (the first one of a world list), resolved against the
                      ///< sweep file's folder
  std::vector<SweepAxis> axes;  ///< in file order (a world list first); the last one varies fastest
  SweepExtend extend;
  std::vector<std::uint64_t> seeds;  ///< noise.seed values, fastest of all; empty: the world's own
  int seeds_line = 0;
  /// `keep: summary`: the runs write no trace (whatever their world's output.trace), so a large
  /// study's run folders hold summaries only; `keep: all` (the default) keeps every trace.
  bool keep_traces = true;

  /// Points (axis combinations) times max(1, seeds).
  std::uint64_t run_count() const;
  std::uint64_t point_count() const;
  std::uint64_t seeds_per_point() const { return seeds.empty() ? 1 : seeds.size(); }
};

/// Which value of each axis, and which seed, a run is.
struct SweepRun {
  std::uint64_t run = 0;
  std::uint64_t point = 0;               ///< run / seeds_per_point
  std::vector<std::size_t> value_index;  ///< per axis
  std::size_t seed_index = 0;            ///< into seeds (0 when there are none)
};

/// Reads and checks a sweep file: `file:line: error: key: what is wrong` (exit 2) for unknown
/// keys (did-you-mean), empty axes, bad seeds, a missing world file or more than kMaxSweepRuns.
/// Does not read the world.
core::Result<SweepSpec> ReadSweepFile(const std::string& path);
core::Result<SweepSpec> ParseSweep(const std::string& yaml_text, const std::string& file);

/// Bad input when two axes (or an axis and `seeds`, or two keys of one variant) set the same world
/// value: the same key, or one key inside the other (`graph` and `graph.topology`). Such a sweep
/// would label a run with a value it did not use.
core::Status CheckSweepKeys(const SweepSpec& spec);

/// Run `run` (< run_count()) decomposed: axes in file order, the last axis fastest, seed fastest.
SweepRun DecomposeRun(const SweepSpec& spec, std::uint64_t run);

/// The base world file of a run: its value of the world axis, or `world`.
std::string WorldOf(const SweepSpec& spec, std::uint64_t run);

/// The world overrides of a run: each axis's value (a variant's keys in file order), then
/// noise.seed. A diagnostic about one of them
/// reads `sweep.yaml:7: error: axes.tau_max[2]: tau_max: must be positive, got -1`.
model::WorldOverrides PointOverrides(const SweepSpec& spec, std::uint64_t run);

/// The resolved sweep as JSON (paths absolute), for DIR/sweep.json.
std::string SweepJson(const SweepSpec& spec);
/// Reads DIR/sweep.json back; bad input naming the file when it is missing or malformed.
core::Result<SweepSpec> ReadSweepJson(const std::filesystem::path& path);

}  // namespace tocsim::io

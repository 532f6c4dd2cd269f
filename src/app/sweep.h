#pragma once
/// \file `tocsim sweep`: many runs of one base world, on all cores or on a Slurm cluster.
///
/// The task / gather contract, which every backend keeps:
/// - `tocsim sweep SWEEP.yaml --out DIR` reads the sweep file, resolves and validates every point
///   (the world reader on the overridden world) before anything runs, then writes DIR/sweep.json:
///   the resolved sweep (absolute world path, axes, seeds). Nothing else is needed to run a point.
/// - `tocsim sweep DIR --task I` runs exactly run I (0 <= I < runs) of DIR/sweep.json. It works
///   in DIR/runs/.NNNN.tmp.PID and renames the result to DIR/runs/NNNN: an ordinary run folder
///   (its trace unless `keep: summary`, summary.json, world.yaml, robot.urdf) plus timing.json,
///   or, when the run failed, error.txt with the message. A run folder is therefore whole or
///   absent. Exit 0 when the run succeeded, 1 when it failed, 2 when I or DIR is wrong, 130 when
///   interrupted (nothing kept). Tasks of one sweep may run concurrently on any machine that sees
///   DIR.
/// - A run is done when DIR/runs/NNNN/summary.json is complete and its world.yaml is the
///   resolved point; done runs are skipped unless --force.
/// - `tocsim sweep --gather DIR` aggregates the run folders that exist into sweep.csv, timing.csv,
///   sweep.md and plots/; sweep.csv depends only on the run folders, never on the backend or -j.
/// The backends only decide where the tasks run: sweep_local.cpp spawns them on this machine,
/// sweep_slurm.cpp submits them as a Slurm job array.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/slurm_backend.h"
#include "core/diagnostic.h"
#include "io/sweep_reader.h"

namespace tocsim::app {

/// DIR/runs/NNNN for run `run` (at least four digits, more for big sweeps).
std::filesystem::path RunFolder(const std::filesystem::path& dir, const io::SweepSpec& spec,
                                std::uint64_t run);

/// Loads and checks every point of the sweep (each axis combination, and each seed) as a world,
/// law included, and every duration `extend` may run it for; the first bad one is a diagnostic
/// naming the sweep file's line and axis. Prints a progress line when it takes more than a second,
/// unless `quiet`.
core::Status ValidateSweep(const io::SweepSpec& spec, bool quiet = true);

/// The world.yaml of each point of a sweep (each duration of its extension chain), read once per
/// base world: a run folder belongs to its run only if its world.yaml is one of them.
class PointWorlds {
 public:
  /// `dir`: the sweep folder (its copies of the base worlds, BaseWorldText).
  PointWorlds(const io::SweepSpec& spec, std::filesystem::path dir);
  /// True when folder/world.yaml is the world of run `run` at one of its durations.
  bool Matches(const std::filesystem::path& folder, std::uint64_t run);

 private:
  const io::SweepSpec& spec_;
  std::filesystem::path dir_;
  /// base world file -> its text, and whether it is the sweep folder's copy
  std::map<std::string, std::pair<std::string, bool>> texts_;
};

/// The text of run `run`'s base world: its file, or, when that cannot be read (a sweep folder
/// copied off the machine that ran it), the copy in DIR/worlds/ (*copied then says so).
std::string BaseWorldText(const std::filesystem::path& dir, const io::SweepSpec& spec,
                          std::uint64_t run, bool* copied = nullptr);

/// DIR/.tocsim-build: the build of tocsim (a hash of its executable) that made the runs in a sweep
/// folder; a sweep run by another build runs them all again instead of reusing them.
inline constexpr const char* kBuildFile = ".tocsim-build";

/// The runs not done yet (all of them with `force`), in run order: a run is done when its folder
/// holds a complete summary, no error.txt, and the world of its point.
std::vector<std::uint64_t> PendingRuns(const std::filesystem::path& dir, const io::SweepSpec& spec,
                                       bool force, bool quiet = true);

/// Identifies the folder at `folder` (device and inode), 0 when there is none: a task that ends
/// with its run folder's id unchanged did not write it.
std::uint64_t FolderId(const std::filesystem::path& folder);

/// Replaces `folder` by a failed run folder holding only error.txt with `message` (whole or not
/// at all).
core::Status WriteFailedRunFolder(const std::filesystem::path& folder, const std::string& message);

/// Removes DIR/runs/.NNNN.{tmp,old,log}.PID temporaries whose process is gone (all of them with
/// `all`, once no task of the sweep can still be running).
void RemoveStaleTemporaries(const std::filesystem::path& dir, bool all);

/// The lock on a sweep folder (DIR/.sweep.lock, flock): one `tocsim sweep` at a time writes it.
class SweepLock {
 public:
  /// Bad input naming --out when another live process holds it (with its pid) or when the
  /// folder's filesystem cannot lock files.
  static core::Result<std::shared_ptr<SweepLock>> Acquire(const std::filesystem::path& dir);
  ~SweepLock();
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  SweepLock(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  int fd_;
  std::filesystem::path path_;
};

/// `tocsim sweep DIR --task I`: runs run I of DIR/sweep.json; returns the exit code.
int RunSweepTask(const std::filesystem::path& dir, std::uint64_t run);

/// Bad input naming --task when `run` is not a run of the sweep.
core::Status CheckRunNumber(const io::SweepSpec& spec, std::uint64_t run);

/// A run folder's timing.json, as RunSweepTask writes it.
struct RunTiming {
  double wall_s = 0.0;
  std::optional<double> cpu_s;  ///< user and system; none in a run folder of an older sweep
};
/// The timing of the run folder `folder`; none when it has no (readable) timing.json.
std::optional<RunTiming> ReadRunTiming(const std::filesystem::path& folder);

/// `tocsim sweep DIR --task I J K... [-j N]`: a batch (a Slurm task with --runs-per-task), each
/// run a child `tocsim sweep DIR --task I` as on the local backend, N at a time, progress one line
/// per update into the task's log. Exit 0 when every run succeeded, 1 when one failed (its run
/// folder says why), 2 when a run number or DIR is wrong (nothing runs), 130 when interrupted
/// (the runs finished so far are kept, whole).
int RunSweepBatch(const std::filesystem::path& dir, const std::vector<std::uint64_t>& runs,
                  int jobs, bool quiet);

/// What a backend is asked to do.
struct SweepLaunch {
  std::filesystem::path dir;  ///< the sweep folder, DIR/sweep.json written
  io::SweepSpec spec;
  std::vector<std::uint64_t> runs;  ///< the runs to do, in run order
  int jobs = 1;                     ///< local: processes at once
  SlurmOptions slurm;               ///< slurm: the --partition, --time, ... flags
  bool quiet = false;
  std::shared_ptr<SweepLock> lock;  ///< held while the sweep runs
};

/// Creates DIR/runs, writes DIR/sweep.json and lists the runs not done yet (all of them with
/// `force`): where every backend starts (`tocsim sweep`, `tocsim paper`). Precondition: the spec
/// passed ValidateSweep.
/// Locks DIR first (SweepLock) and removes the temporaries of dead tasks.
core::Result<SweepLaunch> PrepareSweep(const io::SweepSpec& spec, const std::filesystem::path& dir,
                                       bool force, bool quiet = true);

/// The local backend: runs the tasks as child processes of this binary, `jobs` at a time, with a
/// progress line and ETA. Returns an internal diagnostic only when children cannot be started or
/// the sweep was interrupted. A task that ends without writing its run folder (a plugin calling
/// exit(), out of memory, a full disk, a signal) gets a failed run folder saying how it ended.
core::Status RunLocal(const SweepLaunch& launch);

/// The Slurm backend (sweep_slurm.cpp): submits the runs as job arrays of `tocsim sweep DIR --task
/// I` and, unless --no-wait, waits for them. A task that Slurm ended before it wrote its run folder
/// (time limit, cancel) becomes a failed run folder naming the task and its log. Bad input (no
/// sbatch, a job sbatch refuses) is a kBadInput diagnostic; a wait that timed out or a task that
/// can never start is internal (the jobs stay queued). Once the arrays have ended, every submitted
/// run without a new run folder (a task cancelled while pending vanishes from squeue) is a failed
/// run folder naming its task.
core::Status RunSlurm(const SweepLaunch& launch);

/// Counts from a gather.
struct GatherResult {
  std::uint64_t ok = 0, failed = 0, missing = 0;
  std::map<std::string, std::uint64_t> warnings;  ///< warning kind -> runs that had it
  /// more than one seed per point, and no run had noise: the seeds repeated the same runs
  bool seeds_change_nothing = false;
  /// the keys the points' worlds draw at random (robots[] for each robot's) and each distribution,
  /// once each, in the order first met
  std::vector<std::pair<std::string, std::string>> drawn;
  /// the runs' CPU time, user and system, summed from their timing.json (s; timing, so it is
  /// not in sweep.csv or sweep.md, which stay the same bytes for any -j and backend)
  double cpu_s = 0.0;
  /// each failed run's message -> the runs that failed with it
  std::map<std::string, std::vector<std::uint64_t>> failures;
};

/// `tocsim sweep --gather DIR`: writes sweep.csv, timing.csv, sweep.md and plots/ from the run
/// folders there are. A run folder whose world.yaml is not its point's (DIR/sweep.json edited, a
/// folder copied in from another sweep) is a failed row saying so. Plot failures (no gnuplot) are
/// warnings.
core::Result<GatherResult> GatherSweep(const std::filesystem::path& dir, bool plots, bool quiet);

}  // namespace tocsim::app

#pragma once
/// \file `tocsim sweep`: many runs of one base world, on all cores or on a Slurm cluster.
///
/// The task / gather contract, which every backend keeps:
/// - `tocsim sweep SWEEP.yaml --out DIR` reads the sweep file, resolves and validates every point
///   (the world reader on the overridden world) before anything runs, then writes DIR/sweep.json:
///   the resolved sweep (absolute world path, axes, seeds). Nothing else is needed to run a point.
/// - `tocsim sweep DIR --task I` runs exactly run I (0 <= I < runs) of DIR/sweep.json. It works
///   in DIR/runs/.NNNN.tmp.PID and renames the result to DIR/runs/NNNN: an ordinary run folder
///   (trace.csv, summary.json, world.yaml, robot.urdf) plus timing.json, or, when the run failed,
///   error.txt with the message. A run folder is therefore whole or absent. Exit 0 when the run
///   succeeded, 1 when it failed, 2 when I or DIR is wrong, 130 when interrupted (nothing kept).
///   Tasks of one sweep may run concurrently on any machine that sees DIR.
/// - A run is done when DIR/runs/NNNN/summary.json is complete and its world.yaml is the
///   resolved point; done runs are skipped unless --force.
/// - `tocsim sweep --gather DIR` aggregates the run folders that exist into sweep.csv, timing.csv,
///   sweep.md and plots/; sweep.csv depends only on the run folders, never on the backend or -j.
/// The backends only decide where the tasks run: sweep_local.cpp spawns them on this machine,
/// sweep_slurm.cpp submits them as a Slurm job array.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/slurm_backend.h"
#include "core/diagnostic.h"
#include "io/sweep_reader.h"

namespace tocsim::app {

/// DIR/runs/NNNN for run `run` (at least four digits, more for big sweeps).
std::filesystem::path RunFolder(const std::filesystem::path& dir, const io::SweepSpec& spec,
                                std::uint64_t run);

/// Loads and checks every point of the sweep (each axis combination, and each seed) as a world,
/// law included; the first bad one is a diagnostic naming the sweep file's line and axis.
core::Status ValidateSweep(const io::SweepSpec& spec);

/// The runs not done yet (all of them with `force`), in run order.
std::vector<std::uint64_t> PendingRuns(const std::filesystem::path& dir, const io::SweepSpec& spec,
                                       bool force);

/// `tocsim sweep DIR --task I`: runs run I of DIR/sweep.json; returns the exit code.
int RunSweepTask(const std::filesystem::path& dir, std::uint64_t run);

/// What a backend is asked to do.
struct SweepLaunch {
  std::filesystem::path dir;  ///< the sweep folder, DIR/sweep.json written
  io::SweepSpec spec;
  std::vector<std::uint64_t> runs;  ///< the runs to do, in run order
  int jobs = 1;                     ///< local: processes at once
  SlurmOptions slurm;               ///< slurm: the --partition, --time, ... flags
  bool quiet = false;
};

/// Creates DIR/runs, writes DIR/sweep.json and lists the runs not done yet (all of them with
/// `force`): where every backend starts (`tocsim sweep`, `tocsim paper`). Precondition: the spec
/// passed ValidateSweep.
core::Result<SweepLaunch> PrepareSweep(const io::SweepSpec& spec, const std::filesystem::path& dir,
                                       bool force);

/// The local backend: runs the tasks as child processes of this binary, `jobs` at a time, with a
/// progress line and ETA. Returns an internal diagnostic only when children cannot be started or
/// the sweep was interrupted; failed runs are left to the gather.
core::Status RunLocal(const SweepLaunch& launch);

/// The Slurm backend (sweep_slurm.cpp): submits the runs as job arrays of `tocsim sweep DIR --task
/// I` and, unless --no-wait, waits for them. A task that Slurm ended before it wrote its run folder
/// (time limit, cancel) becomes a failed run folder naming the task and its log. Bad input (no
/// sbatch, a job sbatch refuses) is a kBadInput diagnostic; a wait that timed out or a task that
/// can never start is internal (the jobs stay queued).
core::Status RunSlurm(const SweepLaunch& launch);

/// Counts from a gather.
struct GatherResult {
  std::uint64_t ok = 0, failed = 0, missing = 0;
  std::map<std::string, std::uint64_t> warnings;  ///< warning kind -> runs that had it
};

/// `tocsim sweep --gather DIR`: writes sweep.csv, timing.csv, sweep.md and plots/ from the run
/// folders there are. Plot failures (no gnuplot) are warnings.
core::Result<GatherResult> GatherSweep(const std::filesystem::path& dir, bool plots, bool quiet);

}  // namespace tocsim::app

#pragma once
/// \file `tocsim sweep --backend slurm`: the runs not yet done become one Slurm job array (or a
/// chain of arrays when the cluster caps the array size); each task runs `tocsim sweep DIR --task
/// RUN`. The text in and out of Slurm (the sbatch script, sbatch's and squeue's output) is made and
/// read by pure functions, so it is tested without a cluster; SubmitArray and WaitForArrays talk to
/// one.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/diagnostic.h"

namespace tocsim::app {

/// The flags of the Slurm backend.
struct SlurmOptions {
  std::string partition;   ///< --partition; empty: the cluster's default partition
  std::string time_limit;  ///< --time, [D-]HH:MM:SS per task; empty: partition default
  int max_parallel = 0;    ///< --max-parallel, tasks running at once; 0: no cap
  std::vector<std::string> sbatch_args;  ///< --sbatch-arg, each one sbatch option, passed through
  bool wait = true;                      ///< false with --no-wait: return once submitted
  double wait_timeout_s = 86400.0;    ///< --wait-timeout: give up waiting (not the jobs) after this
  std::filesystem::path task_binary;  ///< what the tasks run; empty: this binary (tests set it)
  int runs_per_task = 1;  ///< --runs-per-task: runs one array task does, one after another or -j
  /// --task-time: the wall time a task should take (s); runs_per_task then follows from the
  /// measured cost of a run (0: not given)
  double task_time_s = 0.0;
  int cpus_per_task = 1;  ///< --cpus-per-task: cores of each task; its batch runs that many at once
  std::vector<std::string> setup;  ///< --setup: shell lines the task runs first (module load ...)
  std::string container;           ///< --container: an Apptainer image the tasks run `tocsim` in
};

/// Adds --partition, --time, --max-parallel, --sbatch-arg, --no-wait, --wait-timeout,
/// --runs-per-task, --cpus-per-task, --setup and --container to `sweep`; malformed values fail the
/// parse (exit 2) with a message naming the flag.
void AddSlurmFlags(CLI::App& sweep, SlurmOptions* options);

/// Empty when `text` is a Slurm time limit of the form [D-]HH:MM:SS (minutes and seconds < 60),
/// else what is wrong with it.
std::string CheckTimeLimit(const std::string& text);

/// Empty when `arg` can be passed to sbatch as one option line of the script, else why not.
std::string CheckSbatchArg(const std::string& arg);

/// What the array script runs.
struct ArrayJob {
  std::string name;                   ///< the job's name in squeue, `tocsim-<sweep name>`
  std::filesystem::path tocsim;       ///< absolute path of the binary the tasks run
  std::filesystem::path sweep_dir;    ///< absolute path of the sweep's output folder (shared fs)
  std::size_t max_array_size = 1001;  ///< the cluster's MaxArraySize: array indices stay below it
};

/// DIR/slurm/: the array script, the task map, the job ids and the tasks' logs.
std::filesystem::path SlurmDir(const std::filesystem::path& sweep_dir);

/// Runs per task for a task of `task_time_s` on `cpus_per_task` cores when a run takes
/// `run_cost_s` of wall time on one: floor(task_time_s * cpus / cost), at least 1, at most `runs`.
int RunsPerTask(double task_time_s, double run_cost_s, int cpus_per_task, std::size_t runs);

/// The runs in batches of `runs_per_task` (the last one may be shorter), in run order: batch i is
/// what task i of the arrays runs.
std::vector<std::vector<std::size_t>> BatchRuns(const std::vector<std::size_t>& runs,
                                                int runs_per_task);

/// The task map: line i (0-based) holds the run numbers that task i runs, separated by spaces.
std::string TaskMap(const std::vector<std::vector<std::size_t>>& batches);

/// The sbatch script for arrays of up to `array_size` tasks. Index i of the array whose first task
/// is line `offset` of the task map (the script's first argument, 0 when absent) runs the runs on
/// line offset + i, through `tocsim sweep DIR --task RUN...` (with `-j C` on C cpus per task),
/// after the --setup lines, inside `apptainer exec` with --container.
std::string ArrayScript(const ArrayJob& job, const SlurmOptions& options, std::size_t array_size);

/// `name` as a Slurm job name: characters other than letters, digits, '-', '_' and '.' become '_'.
std::string JobName(const std::string& name);

/// sbatch's --output for the tasks' logs, DIR/slurm/logs/%A_%a.out, with a '%' in DIR escaped.
std::string OutputPattern(const std::filesystem::path& sweep_dir);

/// Empty when sbatch can be given `sweep_dir` (no backslash, which turns its log patterns off, and
/// no line break), else why not.
std::string CheckSlurmPath(const std::filesystem::path& sweep_dir);

/// One sbatch submission: an array over task-map lines [offset, offset + count).
struct ArrayChunk {
  std::size_t offset = 0;
  std::size_t count = 0;
};

/// Splits `task_count` tasks into arrays that each stay within `max_array_size` indices.
std::vector<ArrayChunk> SplitIntoArrays(std::size_t task_count, std::size_t max_array_size);

/// The sbatch command line for one chunk, with the job's name and log pattern as arguments (no
/// #SBATCH-line quoting); chunks after the first start after the previous one ended (afterany: a
/// failed task must not leave the next array pending forever).
std::vector<std::string> SbatchCommand(const ArrayJob& job, const std::filesystem::path& script,
                                       const ArrayChunk& chunk, const SlurmOptions& options,
                                       const std::string& after_job);

/// The job id in `sbatch --parsable`'s output (`123` or `123;cluster`), or why there is none.
core::Result<std::string> ParseJobId(std::string_view sbatch_output);

/// MaxArraySize from `scontrol show config`'s output, or `fallback` when it is not there.
std::size_t ParseMaxArraySize(std::string_view scontrol_output, std::size_t fallback);

/// How many array tasks one squeue job id stands for: `5_3` is one, `5_[0-3,7%2]` is five.
std::size_t TasksInJobId(std::string_view job_id);

/// An array task that ended in a state other than COMPLETED (FAILED, TIMEOUT, CANCELLED, ...).
struct FailedTask {
  std::string job_id;     ///< the array's job id
  std::size_t index = 0;  ///< SLURM_ARRAY_TASK_ID
  std::string state;      ///< squeue's state
  std::string reason;     ///< squeue's reason, such as NonZeroExitCode or TimeLimit
};

/// Tasks of the submitted arrays, counted from squeue's lines `JOBID|STATE|REASON`.
struct ArrayProgress {
  std::size_t pending = 0;
  std::size_t running = 0;
  std::size_t completed = 0;
  std::size_t failed = 0;                ///< ended in any state other than COMPLETED
  std::vector<std::string> stuck;        ///< tasks that will never start, as `JOBID: REASON`
  std::vector<FailedTask> failed_tasks;  ///< the failed ones, where squeue names the task

  /// True when nothing is queued or running any more, or what is queued will never start.
  bool finished() const { return (pending == 0 && running == 0) || !stuck.empty(); }
};

/// Reads `squeue --noheader --states=all --format=%i|%T|%r`.
ArrayProgress ParseSqueue(std::string_view squeue_output);

/// A finished child process: its exit code (-1 when it could not start or was killed) and output.
struct ProgramOutput {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr, interleaved
};

/// Runs `argv[0]` (searched on PATH) with the rest as arguments and collects its output.
ProgramOutput RunProgramCaptured(const std::vector<std::string>& argv);

/// True when `program` is an executable file on PATH.
bool OnPath(const std::string& program);

/// Ok when sbatch is on PATH, else a bad-input diagnostic saying where to run or how to get a
/// cluster.
core::Status CheckSbatch();

/// Writes DIR/slurm/ (task map, array script) and submits the runs `runs`, in batches of
/// options.runs_per_task, as job arrays; returns the job ids. Bad input (no sbatch, sbatch refuses
/// the job) is a kBadInput diagnostic.
core::Result<std::vector<std::string>> SubmitArray(const ArrayJob& job,
                                                   const std::vector<std::size_t>& runs,
                                                   const SlurmOptions& options);

/// Polls squeue until the arrays `job_ids` have finished, a task will never start, or the wait
/// times out (an internal diagnostic; the jobs go on). Prints a progress line unless `quiet`.
core::Result<ArrayProgress> WaitForArrays(const std::vector<std::string>& job_ids,
                                          std::size_t task_count, const SlurmOptions& options,
                                          bool quiet);

/// The absolute path of the running program (/proc/self/exe).
std::filesystem::path ThisBinary();

}  // namespace tocsim::app

// The Slurm backend of `tocsim sweep` : submits the pending runs as job arrays
// of `tocsim sweep DIR --task I` (slurm_backend.h), waits for them, and turns tasks that Slurm
// ended before they wrote their run folder (time limit, cancel, node failure) into failed runs.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <tuple>

#include "app/slurm_backend.h"
#include "app/sweep.h"
#include "core/atomic_file.h"
#include "io/run_folder.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

std::size_t ClusterMaxArraySize() {
  const ProgramOutput out = RunProgramCaptured({"scontrol", "show", "config"});
  return ParseMaxArraySize(out.exit_code == 0 ? out.output : "", 1001);
}

// the last non-empty line of a task's log, or ""
std::string LastLogLine(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last.size() > 300 ? last.substr(0, 300) + "..." : last;
}

// every submitted run whose folder the arrays did not replace becomes a failed run naming its task:
// a task Slurm ended (time limit, cancel, node failure) and, once all arrays ended (`all`), one
// cancelled while still pending, which vanishes from squeue without a trace
void RecordSlurmFailures(const SweepLaunch& launch, const ArrayJob& job,
                         const std::vector<std::string>& job_ids, const ArrayProgress& progress,
                         const std::vector<std::uint64_t>& folder_ids, bool all) {
  std::map<std::pair<std::string, std::size_t>, const FailedTask*> ended;
  for (const FailedTask& task : progress.failed_tasks) ended[{task.job_id, task.index}] = &task;
  const std::size_t per_task = static_cast<std::size_t>(std::max(launch.slurm.runs_per_task, 1));
  for (std::size_t i = 0; i < launch.runs.size(); ++i) {
    const fs::path folder = RunFolder(launch.dir, launch.spec, launch.runs[i]);
    const std::uint64_t id = FolderId(folder);
    if (id != 0 && id != folder_ids[i]) continue;  // the task wrote it
    const std::size_t line = i / per_task;         // of the task map: the task that had run i
    const std::size_t k =
        std::min(line / std::max<std::size_t>(job.max_array_size, 1), job_ids.size() - 1);
    const std::size_t index = line - k * job.max_array_size;
    const std::string task = job_ids[k] + "_" + std::to_string(index);
    const fs::path log = SlurmDir(job.sweep_dir) / "logs" / (task + ".out");
    const auto it = ended.find({job_ids[k], index});
    if (it == ended.end() && !all) continue;  // may still run
    std::string message = "error: slurm task " + task;
    if (it != ended.end()) {
      message += " ended " + it->second->state + " (" + it->second->reason + ")";
    } else {
      message += " ended without writing its run folder (cancelled before it started, or killed)";
    }
    const std::string said = LastLogLine(log);
    message += "; its log: " + log.string() + (said.empty() ? "" : " (last line: " + said + ")");
    if (auto s = WriteFailedRunFolder(folder, message); !s)
      std::fprintf(stderr, "warning: %s\n", s.error().ToString().c_str());
  }
}

// the mean wall time of the sweep's finished runs that did not fail (their timing.json), and
// how many there were
std::pair<double, std::size_t> MeasuredRunCost(const SweepLaunch& launch) {
  double sum_s = 0.0;
  std::size_t n = 0;
  for (std::uint64_t run = 0; run < launch.spec.run_count(); ++run) {
    const fs::path folder = RunFolder(launch.dir, launch.spec, run);
    const std::optional<RunTiming> timing = ReadRunTiming(folder);
    if (!timing || fs::exists(io::In(folder, io::kErrorFile))) continue;
    sum_s += timing->wall_s;
    ++n;
  }
  return {n > 0 ? sum_s / static_cast<double>(n) : 0.0, n};
}

// --task-time: the runs per task from the cost of a run, measured on the finished runs or, when
// there are none, on the first pending run, run here with this binary (it is then done and not
// submitted; if it failed, it is submitted with the others)
core::Result<SweepLaunch> BatchForTaskTime(const SweepLaunch& launch) {
  SweepLaunch out = launch;
  auto [cost_s, measured] = MeasuredRunCost(launch);
  if (measured == 0) {
    SweepLaunch probe = launch;
    probe.runs = {launch.runs.front()};
    probe.jobs = 1;
    probe.quiet = true;
    if (!launch.quiet)
      std::fprintf(stderr, "slurm: timing run %llu here for --task-time\n",
                   static_cast<unsigned long long>(probe.runs.front()));
    if (auto s = RunLocal(probe); !s) return s.error();
    const fs::path folder = RunFolder(launch.dir, launch.spec, probe.runs.front());
    if (!fs::exists(io::In(folder, io::kErrorFile))) out.runs.erase(out.runs.begin());
    std::tie(cost_s, measured) = MeasuredRunCost(launch);
    if (measured == 0) cost_s = 1.0;  // it failed: no cost known, one second assumed
  }
  out.slurm.runs_per_task =
      RunsPerTask(launch.slurm.task_time_s, cost_s, launch.slurm.cpus_per_task, out.runs.size());
  if (!launch.quiet) {
    std::fprintf(stderr,
                 "slurm: %.3g s per run (mean of %zu): %d runs per task for --task-time %g\n",
                 cost_s, measured, out.slurm.runs_per_task, launch.slurm.task_time_s);
  }
  return out;
}

// submits the runs (batched as launch.slurm says) and, unless --no-wait, waits for them
core::Status Submit(const SweepLaunch& launch) {
  const SlurmOptions& options = launch.slurm;
  const fs::path binary = options.task_binary.empty() ? ThisBinary() : options.task_binary;
  const ArrayJob job{"tocsim-" + launch.spec.name, binary, fs::absolute(launch.dir),
                     ClusterMaxArraySize()};
  const std::vector<std::size_t> runs(launch.runs.begin(), launch.runs.end());
  std::vector<std::uint64_t> folder_ids;
  for (const std::uint64_t run : launch.runs)
    folder_ids.push_back(FolderId(RunFolder(launch.dir, launch.spec, run)));
  auto ids = SubmitArray(job, runs, options);
  if (!ids) return ids.error();
  const std::vector<std::string>& job_ids = ids.value();
  const std::size_t per_task = static_cast<std::size_t>(std::max(options.runs_per_task, 1));
  const std::size_t tasks = (runs.size() + per_task - 1) / per_task;
  if (!launch.quiet || !options.wait) {
    std::fprintf(stderr, "slurm: submitted %zu runs in %zu tasks as job %s%s (%s)\n", runs.size(),
                 tasks, job_ids.front().c_str(),
                 job_ids.size() > 1 ? " and the arrays chained after it" : "",
                 (SlurmDir(job.sweep_dir) / "array.sbatch").c_str());
  }
  if (!options.wait) {
    std::fprintf(stderr, "slurm: once it has run: tocsim sweep --gather %s\n",
                 job.sweep_dir.c_str());
    return core::Ok{};
  }
  auto progress = WaitForArrays(job_ids, tasks, options, launch.quiet);
  if (!progress) return progress.error();
  if (!progress->stuck.empty()) {
    RecordSlurmFailures(launch, job, job_ids, *progress, folder_ids, false);
    return core::Internal("slurm task " + progress->stuck.front() + " will never start; scancel " +
                          job_ids.front() + ", fix the cause and run the sweep again");
  }
  RecordSlurmFailures(launch, job, job_ids, *progress, folder_ids, true);
  RemoveStaleTemporaries(launch.dir, true);  // no task of these arrays runs any more
  return core::Ok{};
}

}  // namespace

core::Status RunSlurm(const SweepLaunch& launch) {
  if (auto s = CheckSbatch(); !s) return s;
  if (launch.runs.empty()) return core::Ok{};
  if (launch.slurm.task_time_s <= 0.0) return Submit(launch);
  auto batched = BatchForTaskTime(launch);
  if (!batched) return batched.error();
  if (batched->runs.empty()) return core::Ok{};
  return Submit(*batched);
}

}  // namespace tocsim::app

// The Slurm backend of `tocsim sweep` : submits the pending runs as job arrays
// of `tocsim sweep DIR --task I` (slurm_backend.h), waits for them, and turns tasks that Slurm
// ended before they wrote their run folder (time limit, cancel, node failure) into failed runs.
#include <algorithm>
#include <cstdio>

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

// a failed run folder holding only error.txt, written whole (temporary folder, then rename)
void WriteFailedRun(const fs::path& folder, const std::string& message) {
  const fs::path tmp = folder.parent_path() / ("." + folder.filename().string() + ".tmp.slurm");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec || !core::WriteFileAtomically(io::In(tmp, io::kErrorFile), message + "\n")) return;
  fs::rename(tmp, folder, ec);
  if (ec) fs::remove_all(tmp, ec);
}

// tasks that Slurm ended without a run folder (the task's own failures write error.txt themselves)
void RecordSlurmFailures(const SweepLaunch& launch, const ArrayJob& job,
                         const std::vector<std::string>& job_ids, const ArrayProgress& progress) {
  for (const FailedTask& task : progress.failed_tasks) {
    const auto k = std::find(job_ids.begin(), job_ids.end(), task.job_id) - job_ids.begin();
    const std::size_t line = static_cast<std::size_t>(k) * job.max_array_size + task.index;
    if (k >= static_cast<long>(job_ids.size()) || line >= launch.runs.size()) continue;
    const fs::path folder = RunFolder(launch.dir, launch.spec, launch.runs[line]);
    if (fs::exists(folder)) continue;
    const std::string log = (SlurmDir(job.sweep_dir) / "logs" /
                             (task.job_id + "_" + std::to_string(task.index) + ".out"))
                                .string();
    WriteFailedRun(folder, "slurm task " + task.job_id + "_" + std::to_string(task.index) +
                               " ended " + task.state + " (" + task.reason + "); its log: " + log);
  }
}

}  // namespace

core::Status RunSlurm(const SweepLaunch& launch) {
  if (auto s = CheckSbatch(); !s) return s;
  if (launch.runs.empty()) return core::Ok{};
  const SlurmOptions& options = launch.slurm;
  const fs::path binary = options.task_binary.empty() ? ThisBinary() : options.task_binary;
  const ArrayJob job{"tocsim-" + launch.spec.name, binary, fs::absolute(launch.dir),
                     ClusterMaxArraySize()};
  const std::vector<std::size_t> runs(launch.runs.begin(), launch.runs.end());
  auto ids = SubmitArray(job, runs, options);
  if (!ids) return ids.error();
  const std::vector<std::string>& job_ids = ids.value();
  if (!launch.quiet || !options.wait) {
    std::fprintf(stderr, "slurm: submitted %zu runs as job %s%s (%s)\n", runs.size(),
                 job_ids.front().c_str(),
                 job_ids.size() > 1 ? " and the arrays chained after it" : "",
                 (SlurmDir(job.sweep_dir) / "array.sbatch").c_str());
  }
  if (!options.wait) {
    std::fprintf(stderr, "slurm: once it has run: tocsim sweep --gather %s\n",
                 job.sweep_dir.c_str());
    return core::Ok{};
  }
  auto progress = WaitForArrays(job_ids, runs.size(), options, launch.quiet);
  if (!progress) return progress.error();
  RecordSlurmFailures(launch, job, job_ids, *progress);
  if (!progress->stuck.empty()) {
    return core::Internal("slurm task " + progress->stuck.front() + " will never start; scancel " +
                          job_ids.front() + ", fix the cause and run the sweep again");
  }
  return core::Ok{};
}

}  // namespace tocsim::app

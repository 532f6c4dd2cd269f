// `tocsim sweep`: a study of many runs from a sweep file, its tasks and its gather (sweep.h).
#include <cstdio>
#include <memory>
#include <thread>

#include "app/commands.h"
#include "app/run_pipeline.h"
#include "app/sweep.h"
#include "core/atomic_file.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string target, out, backend = "local", gather;
  int jobs = 0;
  std::vector<std::uint64_t> tasks;
  bool force = false, quiet = false, no_plots = false;
  SlurmOptions slurm;
};

// the flags of AddSlurmFlags, which mean nothing to the local backend
constexpr const char* kSlurmFlags[] = {"--partition",     "--time",          "--max-parallel",
                                       "--sbatch-arg",    "--no-wait",       "--wait-timeout",
                                       "--runs-per-task", "--cpus-per-task", "--setup",
                                       "--container",     "--task-time"};

int DefaultJobs() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

// prints what the gather found and returns the sweep's exit code: 1 when some run failed
int ReportGather(const fs::path& dir, const GatherResult& g, bool quiet) {
  if (!quiet) {
    std::printf("%s/{sweep.csv,sweep.md,timing.csv,plots/}: %llu ok, %llu failed",
                dir.string().c_str(), static_cast<unsigned long long>(g.ok),
                static_cast<unsigned long long>(g.failed));
    if (g.missing) std::printf(", %llu not finished", static_cast<unsigned long long>(g.missing));
    std::printf("; %.3g s of CPU time in the runs (timing.csv)\n", g.cpu_s);
  }
  const auto total = static_cast<unsigned long long>(g.ok + g.failed + g.missing);
  if (g.failed) {
    std::fprintf(stderr, "error: %llu of %llu runs failed; their messages are in %s/sweep.csv\n",
                 static_cast<unsigned long long>(g.failed), total, dir.string().c_str());
  }
  if (g.missing) {
    // a study with runs missing is not a result: its means are over fewer seeds than asked
    std::fprintf(stderr,
                 "error: %llu of %llu runs have no run folder (not run yet, still running, or "
                 "lost); run the same sweep again to do them\n",
                 static_cast<unsigned long long>(g.missing), total);
  }
  return g.failed || g.missing ? 1 : 0;
}

int RunSweep(const SweepArgs& args) {
  if (args.backend != "local" && args.backend != "slurm") {
    return Report(core::BadInput("", 0, "--backend",
                                 "unknown backend '" + args.backend + "'; backends: local, slurm"));
  }
  if (auto s = args.backend == "slurm" ? CheckSbatch() : core::Status(core::Ok{}); !s)
    return Report(s.error());
  // read and check everything before anything is written
  auto spec = io::ReadSweepFile(args.target);
  if (!spec) return Report(spec.error());
  if (auto s = ValidateSweep(*spec, args.quiet); !s) return Report(s.error());
  const fs::path dir = args.out.empty() ? fs::path("sweeps") / spec->name : fs::path(args.out);
  std::error_code ec;  // a path the OS refuses counts as absent; PrepareSweep then names why
  const bool dir_existed = fs::exists(dir, ec), slurm_dir_existed = fs::exists(SlurmDir(dir), ec);
  auto prepared = PrepareSweep(*spec, dir, args.force, args.quiet);
  if (!prepared) return Report(prepared.error());
  SweepLaunch& launch = *prepared;
  launch.jobs = args.jobs > 0 ? args.jobs : DefaultJobs();
  launch.quiet = args.quiet;
  launch.slurm = args.slurm;
  if (!args.quiet) {
    std::fprintf(
        stderr, "[%s] %llu runs, %llu done already, %zu to run%s\n", spec->name.c_str(),
        static_cast<unsigned long long>(spec->run_count()),
        static_cast<unsigned long long>(spec->run_count() - launch.runs.size()), launch.runs.size(),
        args.backend == "local" ? (" on " + std::to_string(launch.jobs) + " processes").c_str()
                                : " on Slurm");
  }
  if (auto s = args.backend == "slurm" ? RunSlurm(launch) : RunLocal(launch); !s) {
    if (s.error().exit_code() == 2 && !fs::exists(SlurmDir(dir) / "job_ids.txt", ec)) {
      // refused before anything was submitted (sbatch said no): nothing is left behind, a
      // --task-time timing run included
      if (!dir_existed) fs::remove_all(dir, ec);
      if (dir_existed && !slurm_dir_existed) fs::remove_all(SlurmDir(dir), ec);
      return Report(s.error());
    }
    // what finished is kept and gathered; the next start goes on from there
    (void)GatherSweep(launch.dir, false, true);
    return Report(s.error());
  }
  if (args.backend == "slurm" && !args.slurm.wait) return 0;  // submitted; --gather DIR later
  auto g = GatherSweep(launch.dir, !args.no_plots, args.quiet);
  if (!g) return Report(g.error());
  return ReportGather(launch.dir, *g, args.quiet);
}

}  // namespace

void RegisterSweep(CLI::App& app, Action* action) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a study: the cartesian product of a sweep file's axes (dotted world keys, as in --set) "
      "times its seeds, each run an ordinary run folder DIR/runs/NNNN/, then DIR/sweep.csv (one "
      "row "
      "per run), DIR/sweep.md (mean and 95 % Student-t interval per point), DIR/timing.csv and "
      "DIR/plots/. Runs already done are skipped, so an interrupted sweep goes on where it "
      "stopped.\n"
      "  tocsim sweep SWEEP.yaml [--out DIR] [-j N] [--backend local|slurm] [--force]\n"
      "  tocsim sweep DIR --task I     run exactly run I of a resolved sweep folder\n"
      "  tocsim sweep DIR --task I J... [-j N]   a batch of them, N at a time (a Slurm task)\n"
      "  tocsim sweep --gather DIR     aggregate the runs that have finished");
  cmd->add_option("target", args->target, "The sweep file (YAML), or with --task the sweep folder");
  cmd->add_option("--out", args->out, "Output folder (default sweeps/<name>/)");
  cmd->add_option("-j,--jobs", args->jobs, "Runs at once on this machine (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--backend", args->backend, "local (default) or slurm");
  cmd->add_flag("--force", args->force, "Run every run again, done or not");
  cmd->add_option("--task", args->tasks,
                  "Run exactly run I of the sweep folder given as target (several: a batch)")
      ->check(NonNegativeInteger())
      ->delimiter(',');
  cmd->add_option("--gather", args->gather, "Aggregate the finished runs of this sweep folder");
  cmd->add_flag("--no-plots", args->no_plots, "Skip plots/");
  AddSlurmFlags(*cmd, &args->slurm);
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, cmd, action] {
    *action = [args, cmd]() -> int {
      if (cmd->count("--gather")) {
        if (!args->target.empty() || cmd->count("--task")) {
          return Report(core::BadInput("", 0, "--gather",
                                       "takes the sweep folder alone (no SWEEP.yaml, no --task)"));
        }
        auto g = GatherSweep(args->gather, !args->no_plots, args->quiet);
        if (!g) return Report(g.error());
        return ReportGather(args->gather, *g, args->quiet);
      }
      if (args->target.empty()) {
        return Report(
            core::BadInput("", 0, "sweep", "give a sweep file, DIR --task I, or --gather DIR"));
      }
      for (const char* flag : kSlurmFlags) {
        if (args->backend != "slurm" && cmd->count(flag)) {
          return Report(core::BadInput("", 0, flag, "applies to --backend slurm only"));
        }
      }
      if (!args->tasks.empty()) {
        if (args->tasks.size() == 1 && args->jobs == 0)
          return RunSweepTask(args->target, args->tasks.front());
        return RunSweepBatch(args->target, args->tasks, args->jobs, args->quiet);
      }
      return RunSweep(*args);
    };
  });
}

}  // namespace tocsim::app

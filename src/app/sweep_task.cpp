// One run of a resolved sweep (`tocsim sweep DIR --task I`), the checks before a sweep starts, and
// which runs are already done. See sweep.h for the contract.
#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "app/run_pipeline.h"
#include "app/sweep.h"
#include "core/atomic_file.h"
#include "factory/factory.h"
#include "io/run_folder.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the run folder holds a complete summary and the world of this point, and the run did not fail
// (a run that stopped at run time has a summary up to the stop and error.txt: it runs again)
bool RunIsDone(const fs::path& folder, const std::string& expected_world) {
  if (fs::exists(io::In(folder, io::kErrorFile))) return false;
  auto summary = io::Summary::Read(folder);
  if (!summary || !summary->Present("convergence_time")) return false;
  return ReadText(io::In(folder, io::kWorldFile)) == expected_world;
}

// replaces `final` by `fresh` so that a reader sees the old folder or the new one, never a mix
core::Status ReplaceFolder(const fs::path& fresh, const fs::path& final) {
  std::error_code ec;
  const fs::path old = final.parent_path() /
                       ("." + final.filename().string() + ".old." + std::to_string(::getpid()));
  if (fs::exists(final)) {
    fs::remove_all(old, ec);
    fs::rename(final, old, ec);
    if (ec) return core::Internal("cannot move " + final.string() + " aside: " + ec.message());
  }
  fs::rename(fresh, final, ec);
  if (ec)
    return core::Internal("cannot rename " + fresh.string() + " to " + final.string() + ": " +
                          ec.message());
  fs::remove_all(old, ec);
  return core::Ok{};
}

// the overrides of `run` with the k-th duration of its extension chain (none for k = 0)
model::WorldOverrides AttemptOverrides(const io::SweepSpec& spec, std::uint64_t run,
                                       const std::vector<double>& chain, std::size_t k) {
  model::WorldOverrides o = io::RunOverrides(spec, run);
  if (k > 0) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), chain[k]);
    model::WorldOverride d("duration", std::string(buf, r.ptr));
    d.origin = spec.file;
    d.origin_line = spec.extend.line;
    d.origin_key = "extend";
    d.world_key_in_message = true;
    o.push_back(std::move(d));
  }
  return o;
}

// the durations run `run` may have been run for: its world's, then the extension's (sweep.h)
std::vector<double> ChainOf(const io::SweepSpec& spec, std::uint64_t run, const std::string& text) {
  auto world = io::LoadWorldFromText(text, io::WorldOf(spec, run), io::RunOverrides(spec, run));
  return world ? io::DurationChain(world->spec.duration_s, spec.extend) : std::vector<double>{};
}

// runs `run` into `out`; while it has not converged, again with the next duration of its chain
core::Result<model::RunSummary> RunAttempts(const io::SweepSpec& spec, std::uint64_t run,
                                            const fs::path& out) {
  const std::string path = io::WorldOf(spec, run);
  const std::vector<double> chain = ChainOf(spec, run, ReadText(path));
  for (std::size_t k = 0;; ++k) {
    auto world = io::LoadWorld(path, AttemptOverrides(spec, run, chain, k));
    if (!world) return world.error();
    RunRequest request;
    request.out_dir = out;
    request.quiet = true;
    // the runs are the sweep's parallelism (-j N local processes, one CPU per Slurm task): each
    // run steps on one thread, which never changes its result
    request.engine_options.threads = 1;
    auto summary = RunWorld(*world, request);
    if (!summary || summary->convergence_time_s || k + 1 >= chain.size() || g_interrupted.load())
      return summary;
  }
}

}  // namespace

fs::path RunFolder(const fs::path& dir, const io::SweepSpec& spec, std::uint64_t run) {
  const std::size_t width = std::max<std::size_t>(4, std::to_string(spec.run_count() - 1).size());
  std::string n = std::to_string(run);
  if (n.size() < width) n.insert(0, width - n.size(), '0');
  return io::In(dir, io::kSweepRunsDir) / n;
}

core::Status ValidateSweep(const io::SweepSpec& spec) {
  std::map<std::string, std::string> texts;
  // every axis combination once (with the first seed); a seed is valid in any point
  for (std::uint64_t point = 0; point < spec.point_count(); ++point) {
    const std::uint64_t run = point * spec.seeds_per_point();
    const std::string path = io::WorldOf(spec, run);
    if (!texts.count(path)) texts[path] = ReadText(path);
    auto world = io::LoadWorldFromText(texts[path], path, io::RunOverrides(spec, run));
    if (!world) return world.error();
    auto controller = sim::MakeController(*world);
    if (!controller) return controller.error();
  }
  return core::Ok{};
}

std::vector<std::uint64_t> PendingRuns(const fs::path& dir, const io::SweepSpec& spec, bool force) {
  std::vector<std::uint64_t> pending;
  std::map<std::string, std::string> texts;
  for (std::uint64_t run = 0; run < spec.run_count(); ++run) {
    const fs::path folder = RunFolder(dir, spec, run);
    const std::string path = io::WorldOf(spec, run);
    bool done = false;
    if (!force && fs::exists(io::In(folder, io::kSummaryFile))) {
      if (!texts.count(path)) texts[path] = ReadText(path);
      // done at any duration of its chain: an extended run keeps the duration it converged at
      const std::vector<double> chain = ChainOf(spec, run, texts[path]);
      for (std::size_t k = 0; k < chain.size() && !done; ++k) {
        auto world =
            io::LoadWorldFromText(texts[path], path, AttemptOverrides(spec, run, chain, k));
        if (!world) continue;
        auto expected = io::RunFolderWorldYaml(*world);
        done = expected && RunIsDone(folder, *expected);
      }
    }
    if (!done) pending.push_back(run);
  }
  return pending;
}

core::Result<SweepLaunch> PrepareSweep(const io::SweepSpec& spec, const fs::path& dir, bool force) {
  SweepLaunch launch;
  launch.dir = dir;
  launch.spec = spec;
  std::error_code ec;
  fs::create_directories(io::In(dir, io::kSweepRunsDir), ec);
  if (ec) return core::Internal("cannot create " + dir.string() + ": " + ec.message());
  if (auto s = core::WriteFileAtomically(io::In(dir, io::kSweepSpecFile), io::SweepJson(spec)); !s)
    return s.error();
  launch.runs = PendingRuns(dir, spec, force);
  return launch;
}

int RunSweepTask(const fs::path& dir, std::uint64_t run) {
  auto spec = io::ReadSweepJson(io::In(dir, io::kSweepSpecFile));
  if (!spec) return Report(spec.error());
  if (run >= spec->run_count()) {
    return Report(core::BadInput("", 0, "--task",
                                 "run " + std::to_string(run) + " does not exist (the sweep has " +
                                     std::to_string(spec->run_count()) + " runs, 0 to " +
                                     std::to_string(spec->run_count() - 1) + ")"));
  }
  const fs::path final = RunFolder(dir, *spec, run);
  const fs::path tmp = final.parent_path() /
                       ("." + final.filename().string() + ".tmp." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return Report(core::Internal("cannot create " + tmp.string() + ": " + ec.message()));

  const auto start = std::chrono::steady_clock::now();
  std::optional<core::Diagnostic> failure;
  if (auto summary = RunAttempts(*spec, run, tmp); !summary) failure = summary.error();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (g_interrupted.load()) {
    fs::remove_all(tmp, ec);
    return 130;
  }
  if (failure) {
    if (auto s = core::WriteFileAtomically(io::In(tmp, io::kErrorFile), failure->ToString() + "\n");
        !s)
      return Report(s.error());
  }
  nlohmann::ordered_json timing;
  timing["wall_s"] = wall_s;
  if (auto s =
          core::WriteFileAtomically(io::In(tmp, io::kSweepRunTimingFile), timing.dump() + "\n");
      !s)
    return Report(s.error());
  if (auto s = ReplaceFolder(tmp, final); !s) return Report(s.error());
  if (failure) {
    std::fprintf(stderr, "run %llu failed: %s\n", static_cast<unsigned long long>(run),
                 failure->ToString().c_str());
    return 1;
  }
  return 0;
}

}  // namespace tocsim::app

// One run of a resolved sweep (`tocsim sweep DIR --task I`), the checks before a sweep starts, and
// which runs are already done. See sweep.h for the contract.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "app/run_pipeline.h"
#include "app/sweep.h"
#include "core/atomic_file.h"
#include "io/trace_writer.h"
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

// the run folder holds a complete summary and the world of this point
bool RunIsDone(const fs::path& folder, const std::string& expected_world) {
  std::ifstream in(folder / "summary.json", std::ios::binary);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object() || !j.contains("convergence_time")) return false;
  } catch (const std::exception&) {
    return false;
  }
  return ReadText(folder / "world.yaml") == expected_world;
}

// replaces `final` by `fresh` so that a reader sees the old folder or the new one, never a mix
core::Status ReplaceFolder(const fs::path& fresh, const fs::path& final) {
  std::error_code ec;
  const fs::path old = final.parent_path() / ("." + final.filename().string() + ".old." + std::to_string(::getpid()));
  if (fs::exists(final)) {
    fs::remove_all(old, ec);
    fs::rename(final, old, ec);
    if (ec) return core::Internal("cannot move " + final.string() + " aside: " + ec.message());
  }
  fs::rename(fresh, final, ec);
  if (ec) return core::Internal("cannot rename " + fresh.string() + " to " + final.string() + ": " + ec.message());
  fs::remove_all(old, ec);
  return core::Ok{};
}

}  // namespace

fs::path RunFolder(const fs::path& dir, const io::SweepSpec& spec, std::uint64_t run) {
  const std::size_t width = std::max<std::size_t>(4, std::to_string(spec.run_count() - 1).size());
  std::string n = std::to_string(run);
  if (n.size() < width) n.insert(0, width - n.size(), '0');
  return dir / "runs" / n;
}

core::Status ValidateSweep(const io::SweepSpec& spec) {
  const std::string text = ReadText(spec.world);
  // every axis combination once (with the first seed); a seed is valid in any point
  for (std::uint64_t point = 0; point < spec.point_count(); ++point) {
    auto world = io::LoadWorldFromText(text, spec.world, io::RunOverrides(spec, point * spec.seeds_per_point()));
    if (!world) return world.error();
    auto controller = sim::MakeController(*world);
    if (!controller) return controller.error();
  }
  return core::Ok{};
}

std::vector<std::uint64_t> PendingRuns(const fs::path& dir, const io::SweepSpec& spec, bool force) {
  std::vector<std::uint64_t> pending;
  const std::string text = ReadText(spec.world);
  for (std::uint64_t run = 0; run < spec.run_count(); ++run) {
    const fs::path folder = RunFolder(dir, spec, run);
    bool done = false;
    if (!force && fs::exists(folder / "summary.json")) {
      auto world = io::LoadWorldFromText(text, spec.world, io::RunOverrides(spec, run));
      if (world) {
        auto expected = io::RunFolderWorldYaml(*world);
        done = expected && RunIsDone(folder, *expected);
      }
    }
    if (!done) pending.push_back(run);
  }
  return pending;
}

int RunSweepTask(const fs::path& dir, std::uint64_t run) {
  auto spec = io::ReadSweepJson(dir / "sweep.json");
  if (!spec) return Report(spec.error());
  if (run >= spec->run_count()) {
    return Report(core::BadInput("", 0, "--task",
                                 "run " + std::to_string(run) + " does not exist (the sweep has " +
                                     std::to_string(spec->run_count()) + " runs, 0 to " +
                                     std::to_string(spec->run_count() - 1) + ")"));
  }
  const fs::path final = RunFolder(dir, *spec, run);
  const fs::path tmp = final.parent_path() / ("." + final.filename().string() + ".tmp." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return Report(core::Internal("cannot create " + tmp.string() + ": " + ec.message()));

  const auto start = std::chrono::steady_clock::now();
  std::optional<core::Diagnostic> failure;
  auto world = io::LoadWorld(spec->world, io::RunOverrides(*spec, run));
  if (!world) {
    failure = world.error();
  } else {
    RunRequest request;
    request.out_dir = tmp;
    request.quiet = true;
    auto summary = RunWorld(*world, request);
    if (!summary) failure = summary.error();
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (g_interrupted.load()) {
    fs::remove_all(tmp, ec);
    return 130;
  }
  if (failure) {
    if (auto s = core::WriteFileAtomically(tmp / "error.txt", failure->ToString() + "\n"); !s) return Report(s.error());
  }
  nlohmann::ordered_json timing;
  timing["wall_s"] = wall_s;
  if (auto s = core::WriteFileAtomically(tmp / "timing.json", timing.dump() + "\n"); !s) return Report(s.error());
  if (auto s = ReplaceFolder(tmp, final); !s) return Report(s.error());
  if (failure) {
    std::fprintf(stderr, "run %llu failed: %s\n", static_cast<unsigned long long>(run), failure->ToString().c_str());
    return 1;
  }
  return 0;
}

}  // namespace tocsim::app

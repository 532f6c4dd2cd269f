// One run of a resolved sweep (`tocsim sweep DIR --task I`), the checks before a sweep starts, and
// which runs are already done. See sweep.h for the contract.
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "app/progress.h"
#include "app/run_pipeline.h"
#include "app/sweep.h"
#include "core/atomic_file.h"
#include "core/pid_lock.h"
#include "factory/factory.h"
#include "io/run_folder.h"
#include "io/world_reader.h"
#include "sim/simulation.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

// this process's CPU time so far, user and system (s)
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the run folder holds a complete summary and the world of this point, and the run did not fail
// (a run that stopped at run time has a summary up to the stop and error.txt: it runs again)
bool RunIsDone(const fs::path& folder) {
  if (fs::exists(io::In(folder, io::kErrorFile))) return false;
  auto summary = io::Summary::Read(folder);
  return summary && summary->Present("convergence_time");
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
  model::WorldOverrides o = io::PointOverrides(spec, run);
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
  auto world = io::ParseWorldSpec(text, io::WorldOf(spec, run), io::PointOverrides(spec, run));
  return world ? io::DurationChain(world->duration_s, spec.extend) : std::vector<double>{};
}

// the sweep folder's copy of base world `index` (0, or the index of a world axis's value)
fs::path WorldCopy(const fs::path& dir, std::size_t index) {
  return io::In(dir, io::kSweepWorldsDir) / (std::to_string(index) + ".yaml");
}

std::size_t WorldIndex(const io::SweepSpec& spec, std::uint64_t run) {
  if (spec.axes.empty() || spec.axes.front().kind != io::SweepAxis::Kind::kWorld) return 0;
  return io::DecomposeRun(spec, run).value_index.front();
}

// the world.yaml run `run` at attempt `overrides` writes; from the spec alone (no URDF, which a
// copied sweep folder's base world may no longer find) when `copied`
core::Result<std::string> ExpectedWorldYaml(const std::string& text, const std::string& path,
                                            const model::WorldOverrides& overrides, bool copied) {
  if (!copied) {
    auto world = io::LoadWorldFromText(text, path, overrides);
    if (!world) return world.error();
    return io::RunFolderWorldYaml(*world);
  }
  auto spec = io::ParseWorldSpec(text, path, overrides);
  if (!spec) return spec.error();
  model::World world;
  world.spec = std::move(*spec);
  return io::RunFolderWorldYaml(world);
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
    request.write_trace = spec.keep_traces;
    // the runs are the sweep's parallelism (-j N local processes, one CPU per Slurm task): each
    // run steps on one thread, which never changes its result
    request.engine_options.threads = 1;
    auto summary = RunWorld(*world, request);
    if (!summary || summary->convergence_time_s || k + 1 >= chain.size() || g_interrupted.load())
      return summary;
  }
}

}  // namespace

std::string BaseWorldText(const fs::path& dir, const io::SweepSpec& spec, std::uint64_t run,
                          bool* copied) {
  std::string text = ReadText(io::WorldOf(spec, run));
  const bool use_copy = text.empty();
  if (use_copy) text = ReadText(WorldCopy(dir, WorldIndex(spec, run)));
  if (copied != nullptr) *copied = use_copy;
  return text;
}

PointWorlds::PointWorlds(const io::SweepSpec& spec, fs::path dir)
    : spec_(spec), dir_(std::move(dir)) {}

bool PointWorlds::Matches(const fs::path& folder, std::uint64_t run) {
  const std::string path = io::WorldOf(spec_, run);
  if (!texts_.count(path)) {
    bool copied = false;
    std::string text = BaseWorldText(dir_, spec_, run, &copied);
    texts_[path] = {std::move(text), copied};
  }
  const auto& [text, copied] = texts_[path];
  const std::string found = ReadText(io::In(folder, io::kWorldFile));
  if (found.empty()) return false;
  // any duration of its chain: an extended run keeps the duration it converged at
  const std::vector<double> chain = ChainOf(spec_, run, text);
  for (std::size_t k = 0; k < chain.size(); ++k) {
    auto expected = ExpectedWorldYaml(text, path, AttemptOverrides(spec_, run, chain, k), copied);
    if (expected && *expected == found) return true;
  }
  return false;
}

std::uint64_t FolderId(const fs::path& folder) {
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) return 0;
  return (static_cast<std::uint64_t>(st.st_dev) << 40) ^ static_cast<std::uint64_t>(st.st_ino);
}

core::Status WriteFailedRunFolder(const fs::path& folder, const std::string& message) {
  const fs::path tmp = folder.parent_path() /
                       ("." + folder.filename().string() + ".tmp." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return core::Internal("cannot create " + tmp.string() + ": " + ec.message());
  if (auto s = core::WriteFileAtomically(io::In(tmp, io::kErrorFile), message + "\n"); !s) {
    fs::remove_all(tmp, ec);
    return s;
  }
  auto s = ReplaceFolder(tmp, folder);
  if (!s) fs::remove_all(tmp, ec);
  return s;
}

void RemoveStaleTemporaries(const fs::path& dir, bool all) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "runs", ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n[0] != '.') continue;
    // .NNNN.tmp.PID, .NNNN.old.PID, .NNNN.log.PID: a task's, removed when its process is gone
    const std::size_t dot = n.rfind('.');
    const std::string pid = n.substr(dot + 1);
    const bool numeric = !pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos;
    const bool dead =
        numeric && ::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH;
    if (all || dead || pid == "slurm") fs::remove_all(e.path(), ec);
  }
}

fs::path RunFolder(const fs::path& dir, const io::SweepSpec& spec, std::uint64_t run) {
  const std::size_t width = std::max<std::size_t>(4, std::to_string(spec.run_count() - 1).size());
  std::string n = std::to_string(run);
  if (n.size() < width) n.insert(0, width - n.size(), '0');
  return io::In(dir, io::kSweepRunsDir) / n;
}

// every attempt `extend` may make of `run` is a world the reader accepts (whole ticks, under the
// tick cap), checked before anything runs rather than after the first attempt
core::Status ValidateAttempts(const io::SweepSpec& spec, std::uint64_t run, const std::string& text,
                              const model::World& world, std::set<std::string>* checked) {
  if (!spec.extend.enabled()) return core::Ok{};
  const double d = world.spec.duration_s;
  const std::uint64_t attempts = io::AttemptCount(d, spec.extend);
  if (attempts > io::kMaxExtendAttempts) {
    char msg[300];
    std::snprintf(
        msg, sizeof(msg),
        "factor %.17g takes %s attempts to grow a %g s run to max_duration %g s, more "
        "than the %llu allowed; use a larger factor",
        spec.extend.factor,
        attempts == std::numeric_limits<std::uint64_t>::max() ? "billions of"
                                                              : std::to_string(attempts).c_str(),
        d, spec.extend.max_duration_s, static_cast<unsigned long long>(io::kMaxExtendAttempts));
    return core::BadInput(spec.file, spec.extend.line, "extend", msg);
  }
  // the attempts depend on the base world, its duration and its tick only
  char key[80];
  std::snprintf(key, sizeof(key), "|%.17g|%.17g", d, world.spec.dt_s);
  if (!checked->insert(io::WorldOf(spec, run) + key).second) return core::Ok{};
  const std::vector<double> chain = io::DurationChain(d, spec.extend);
  for (std::size_t k = 1; k < chain.size(); ++k) {
    auto w =
        io::LoadWorldFromText(text, io::WorldOf(spec, run), AttemptOverrides(spec, run, chain, k));
    if (w) continue;
    if (w.error().file == spec.file) return w.error();
    // about another key than duration (the robots' start, a plugin): still this attempt's doing
    char msg[96];
    std::snprintf(msg, sizeof(msg),
                  "the attempt of %.17g s is not a world the reader accepts: ", chain[k]);
    return core::BadInput(spec.file, spec.extend.line, "extend", msg + w.error().ToString());
  }
  return core::Ok{};
}

core::Status ValidateSweep(const io::SweepSpec& spec, bool quiet) {
  std::map<std::string, std::string> texts;
  std::set<std::string> attempts_checked;
  // a sweep of a million runs takes minutes to check: say so
  Progress progress(
      "[" + spec.name + "] checking " + std::to_string(spec.point_count()) + " points", quiet);
  // every axis combination once (with the first seed); a seed is valid in any point
  for (std::uint64_t point = 0; point < spec.point_count(); ++point) {
    const std::uint64_t run = point * spec.seeds_per_point();
    const std::string path = io::WorldOf(spec, run);
    if (!texts.count(path)) texts[path] = ReadText(path);
    auto world = io::LoadWorldFromText(texts[path], path, io::PointOverrides(spec, run));
    if (!world) return world.error();
    // the reader checks a built-in law's name; a plugin is loaded to see that it loads
    if (!world->spec.controller.plugin_path.empty()) {
      auto controller = factory::MakeController(*world);
      if (!controller) return controller.error();
    }
    if (auto s = ValidateAttempts(spec, run, texts[path], *world, &attempts_checked); !s) return s;
    if (g_interrupted.load()) return core::Internal("interrupted while checking the sweep");
    progress.Update(static_cast<double>(point + 1) / static_cast<double>(spec.point_count()));
  }
  progress.Done();
  return core::Ok{};
}

std::vector<std::uint64_t> PendingRuns(const fs::path& dir, const io::SweepSpec& spec, bool force,
                                       bool quiet) {
  std::vector<std::uint64_t> pending;
  PointWorlds worlds(spec, dir);
  Progress progress("[" + spec.name + "] looking for runs done already", quiet || force);
  for (std::uint64_t run = 0; run < spec.run_count(); ++run) {
    const fs::path folder = RunFolder(dir, spec, run);
    const bool done = !force && RunIsDone(folder) && worlds.Matches(folder, run);
    if (!done) pending.push_back(run);
    progress.Update(static_cast<double>(run + 1) / static_cast<double>(spec.run_count()));
  }
  progress.Done();
  return pending;
}

SweepLock::~SweepLock() {
  // unlinked while still held: a waiter that opened the old file sees it replaced
  ::unlink(path_.c_str());
  ::close(fd_);
}

core::Result<std::shared_ptr<SweepLock>> SweepLock::Acquire(const fs::path& dir) {
  const fs::path path = dir / ".sweep.lock";
  auto fd = core::AcquirePidLock(path, "--out", [&](const std::string& pid) {
    return "another tocsim sweep (pid " + pid + ") is running into " + dir.string() +
           "; wait for it to finish, or choose another --out";
  });
  if (!fd) return fd.error();
  return std::shared_ptr<SweepLock>(new SweepLock(*fd, path));
}

namespace {

// creates `dir` and its missing parents; on failure removes the parents it made (a name the OS
// refuses must not leave an empty sweeps/ behind)
core::Status CreateFolder(const fs::path& dir) {
  std::vector<fs::path> made;
  std::error_code ec;
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    made.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (!ec) return core::Ok{};
  for (const fs::path& p : made) fs::remove(p, ec);  // innermost first; only empty ones go
  std::error_code why;
  fs::create_directories(dir, why);
  return core::BadInput("", 0, "--out",
                        "cannot create " + dir.string() + ": " +
                            (why ? why.message() : std::string("it cannot be made")));
}

// DIR/worlds/K.yaml: each base world's text, for a gather of the folder copied elsewhere
core::Status WriteWorldCopies(const fs::path& dir, const io::SweepSpec& spec) {
  if (auto s = CreateFolder(io::In(dir, io::kSweepWorldsDir)); !s) return s.error();
  const bool axis = !spec.axes.empty() && spec.axes.front().kind == io::SweepAxis::Kind::kWorld;
  const std::vector<std::string> paths = axis ? spec.axes.front().paths : std::vector{spec.world};
  for (std::size_t k = 0; k < paths.size(); ++k) {
    if (auto s = core::WriteFileAtomically(WorldCopy(dir, k), ReadText(paths[k])); !s) return s;
  }
  return core::Ok{};
}

// this build of tocsim: a 64-bit FNV-1a hash of the running executable's bytes (a few ms, once a
// process: the paper job prepares several sweeps), so a rebuilt or upgraded tocsim is told from
// the one that made a folder's runs
std::string HashOfExecutable() {
  std::ifstream in("/proc/self/exe", std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    for (std::streamsize k = 0; k < in.gcount(); ++k) {
      h = (h ^ static_cast<unsigned char>(buf[k])) * 1099511628211ull;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

const std::string& BuildId() {
  static const std::string id = HashOfExecutable();
  return id;
}

// true when the runs already in `dir` were made by another build of tocsim (or one that did not
// say which it was): their numbers need not be this build's, so none of them is reused; the
// folder then names this build
core::Result<bool> RunsOfAnotherBuild(const fs::path& dir, bool quiet) {
  const fs::path file = dir / kBuildFile;
  const std::string build = BuildId() + "\n";
  std::error_code ec;
  const std::string before = fs::exists(file, ec) ? ReadText(file) : std::string();
  if (before == build) return false;
  bool any = false;
  for (const auto& e : fs::directory_iterator(io::In(dir, io::kSweepRunsDir), ec)) {
    any = any || e.is_directory(ec);
  }
  if (auto s = core::WriteFileAtomically(file, build); !s) return s.error();
  if (any && !quiet) {
    std::fprintf(stderr,
                 "tocsim sweep: the runs already in %s were not made by this build of tocsim: "
                 "running them all again\n",
                 dir.string().c_str());
  }
  return any;
}

}  // namespace

core::Result<SweepLaunch> PrepareSweep(const io::SweepSpec& spec, const fs::path& dir, bool force,
                                       bool quiet) {
  SweepLaunch launch;
  launch.dir = dir;
  launch.spec = spec;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    return core::BadInput("", 0, "--out", dir.string() + " exists and is not a folder");
  }
  if (auto s = CreateFolder(dir); !s) return s.error();
  // the lock before anything of an earlier sweep is touched
  auto lock = SweepLock::Acquire(dir);
  if (!lock) return lock.error();
  launch.lock = *lock;
  if (auto s = CreateFolder(io::In(dir, io::kSweepRunsDir)); !s) return s.error();
  if (auto s = core::WriteFileAtomically(io::In(dir, io::kSweepSpecFile), io::SweepJson(spec)); !s)
    return s.error();
  if (auto s = WriteWorldCopies(dir, spec); !s) return s.error();
  // a Slurm task's pid is another machine's: its temporaries go once its arrays have ended
  if (!fs::exists(SlurmDir(dir) / "job_ids.txt", ec)) RemoveStaleTemporaries(dir, false);
  auto other_build = RunsOfAnotherBuild(dir, quiet);
  if (!other_build) return other_build.error();
  launch.runs = PendingRuns(dir, spec, force || *other_build, quiet);
  return launch;
}

core::Status CheckRunNumber(const io::SweepSpec& spec, std::uint64_t run) {
  if (run < spec.run_count()) return core::Ok{};
  return core::BadInput("", 0, "--task",
                        "run " + std::to_string(run) + " does not exist (the sweep has " +
                            std::to_string(spec.run_count()) + " runs, 0 to " +
                            std::to_string(spec.run_count() - 1) + ")");
}

std::optional<RunTiming> ReadRunTiming(const fs::path& folder) {
  std::ifstream in(io::In(folder, io::kSweepRunTimingFile));
  if (!in) return std::nullopt;
  try {
    const nlohmann::json timing = nlohmann::json::parse(in);
    RunTiming t;
    t.wall_s = timing.at("wall_s").get<double>();
    if (timing.contains("cpu_s")) t.cpu_s = timing.at("cpu_s").get<double>();
    return t;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

int RunSweepTask(const fs::path& dir, std::uint64_t run) {
  auto spec = io::ReadSweepJson(io::In(dir, io::kSweepSpecFile));
  if (!spec) return Report(spec.error());
  if (auto s = CheckRunNumber(*spec, run); !s) return Report(s.error());
  const fs::path final = RunFolder(dir, *spec, run);
  const fs::path tmp = final.parent_path() /
                       ("." + final.filename().string() + ".tmp." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return Report(core::Internal("cannot create " + tmp.string() + ": " + ec.message()));

  const auto start = std::chrono::steady_clock::now();
  const double cpu_start_s = CpuSeconds();
  std::optional<core::Diagnostic> failure;
  if (auto summary = RunAttempts(*spec, run, tmp); !summary) failure = summary.error();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_s = CpuSeconds() - cpu_start_s;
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
  timing["cpu_s"] = cpu_s;  // the run's, user and system: what a cluster account is charged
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

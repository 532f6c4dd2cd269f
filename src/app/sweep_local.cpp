// The local backend of `tocsim sweep`: each run is a child process `tocsim sweep DIR --task I`,
// `-j` of them at a time, so a crash in one run (a plugin, a Bullet assert) is that run's failure
// and the numbering and outputs do not depend on the order in which runs finish.
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <string>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/run_pipeline.h"
#include "app/sweep.h"
#include "core/atomic_file.h"
#include "io/run_folder.h"

extern char** environ;

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// `tocsim sweep DIR --task I` as a child with stdout and stderr on /dev/null (the run folder keeps
// the message of a failure); -1 when it cannot be started
pid_t SpawnTask(const fs::path& exe, const fs::path& dir, std::uint64_t run) {
  const std::string e = exe.string(), d = dir.string(), r = std::to_string(run);
  std::vector<char*> argv = {const_cast<char*>(e.c_str()), const_cast<char*>("sweep"),
                             const_cast<char*>(d.c_str()), const_cast<char*>("--task"),
                             const_cast<char*>(r.c_str()), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, e.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

std::string FormatDuration(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

// `[name] 12/40 runs, 1 failed, 0:03 elapsed, ETA 0:07`, rewritten in place on a terminal
class SweepProgress {
 public:
  SweepProgress(std::string name, std::size_t total, bool quiet)
      : name_(std::move(name)),
        total_(total),
        quiet_(quiet),
        tty_(isatty(2) != 0),
        start_(Clock::now()) {}
  void Update(std::size_t done, std::size_t failed, bool force = false) {
    if (quiet_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(tty_ ? 200 : 5000)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string eta = "-";
    if (done > 0)
      eta =
          FormatDuration(elapsed / static_cast<double>(done) * static_cast<double>(total_ - done));
    std::fprintf(stderr, "%s[%s] %zu/%zu runs, %zu failed, %s elapsed, ETA %s%s", tty_ ? "\r" : "",
                 name_.c_str(), done, total_, failed, FormatDuration(elapsed).c_str(), eta.c_str(),
                 tty_ ? "   " : "\n");
    printed_ = true;
  }
  void Done() {
    if (printed_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  std::string name_;
  std::size_t total_;
  bool quiet_, tty_, printed_ = false;
  Clock::time_point start_, last_{};
};

// a child that died without writing its folder (a crash) becomes a failed run
void RecordCrash(const fs::path& folder, int status) {
  std::error_code ec;
  if (fs::exists(io::In(folder, io::kErrorFile)) || fs::exists(io::In(folder, io::kSummaryFile)))
    return;
  fs::create_directories(folder, ec);
  const std::string what =
      WIFSIGNALED(status)
          ? "the run crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
          : "the run exited with code " + std::to_string(WEXITSTATUS(status)) + " without a result";
  (void)core::WriteFileAtomically(io::In(folder, io::kErrorFile), "error: " + what + "\n");
}

}  // namespace

core::Status RunLocal(const SweepLaunch& launch) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return core::Internal("cannot find this program's path: " + ec.message());
  SweepProgress progress(launch.spec.name, launch.runs.size(), launch.quiet);
  std::map<pid_t, std::uint64_t> running;
  std::size_t next = 0, done = 0, failed = 0;
  bool stop = false;
  while ((next < launch.runs.size() && !stop) || !running.empty()) {
    // keep `jobs` children busy
    while (!stop && !g_interrupted.load() && next < launch.runs.size() &&
           static_cast<int>(running.size()) < launch.jobs) {
      const pid_t pid = SpawnTask(exe, launch.dir, launch.runs[next]);
      if (pid < 0) {
        stop = true;
        break;
      }
      running[pid] = launch.runs[next++];
    }
    if (g_interrupted.load()) {
      // SIGTERM to this process alone: pass it on; the terminal's Ctrl-C reached them already
      if (!stop) {
        for (const auto& [pid, run] : running) kill(pid, SIGTERM);
      }
      stop = true;
    }
    if (running.empty()) break;
    // poll, so that a signal to this process is seen while the children run
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      usleep(20000);
      progress.Update(done, failed);
      continue;
    }
    if (pid < 0) return core::Internal("waiting for the runs failed");
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::uint64_t run = it->second;
    running.erase(it);
    const bool interrupted = WIFEXITED(status) && WEXITSTATUS(status) == 130;
    if (interrupted || (g_interrupted.load() && WIFSIGNALED(status))) continue;
    ++done;
    if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
      ++failed;
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 1))
        RecordCrash(RunFolder(launch.dir, launch.spec, run), status);
    }
    progress.Update(done, failed);
  }
  progress.Update(done, failed, true);
  progress.Done();
  if (g_interrupted.load()) {
    return core::Internal("interrupted: " + std::to_string(done) + " of " +
                          std::to_string(launch.runs.size()) +
                          " runs finished; run the same command again to go on from there");
  }
  if (stop) return core::Internal("cannot start a run process (" + exe.string() + ")");
  return core::Ok{};
}

}  // namespace tocsim::app

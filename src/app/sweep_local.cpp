// The local backend of `tocsim sweep`: each run is a child process `tocsim sweep DIR --task I`,
// `-j` of them at a time, so a crash in one run (a plugin, a Bullet assert) is that run's failure
// and the numbering and outputs do not depend on the order in which runs finish.
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/syscall.h>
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

// `tocsim sweep DIR --task I` as a child with stdout on /dev/null and stderr into `log` (the run
// folder keeps the message of a failure; the log tells how a task that wrote nothing ended); -1
// when it cannot be started
pid_t SpawnTask(const fs::path& exe, const fs::path& dir, std::uint64_t run, const fs::path& log) {
  const std::string e = exe.string(), d = dir.string(), r = std::to_string(run);
  std::vector<char*> argv = {const_cast<char*>(e.c_str()), const_cast<char*>("sweep"),
                             const_cast<char*>(d.c_str()), const_cast<char*>("--task"),
                             const_cast<char*>(r.c_str()), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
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

// the last line the task printed, for a failure message
std::string LastLine(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  if (last.size() > 300) last = last.substr(0, 300) + "...";
  return last;
}

// a task that ended without writing its run folder (a plugin calling exit(), out of memory, a
// full disk, a crash) becomes a failed run that says how it ended
void RecordLostRun(const fs::path& folder, int status, const fs::path& log) {
  std::string what;
  if (WIFSIGNALED(status)) {
    what = "the run was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  } else {
    what = "the run exited with code " + std::to_string(WEXITSTATUS(status)) +
           " without writing its run folder";
  }
  const std::string said = LastLine(log);
  what += said.empty() ? " and printed nothing" : "; its last message: " + said;
  if (auto s = WriteFailedRunFolder(folder, "error: " + what); !s) {
    std::fprintf(stderr, "warning: %s\n", s.error().ToString().c_str());
  }
}

// what a task that died mid-run left in runs/: its .NNNN.tmp.PID folder, and the lock and staging
// folder of the run it was writing in there (..NNNN.tmp.PID.lock, ..NNNN.tmp.PID.staging.PID).
// Only those of its own run NNNN: batched Slurm tasks on other nodes share runs/, and a pid is
// unique on one machine only (a run is in one batch, so no other task writes NNNN)
void RemoveTaskTemporaries(const fs::path& runs, const std::string& run_name, pid_t pid) {
  const std::string tag = "." + run_name + ".tmp." + std::to_string(pid);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(runs, ec)) {
    const std::string n = e.path().filename().string();
    const std::size_t at = n.find(tag);
    if (n.empty() || n[0] != '.' || at == std::string::npos) continue;
    const std::size_t end = at + tag.size();
    if (end == n.size() || n[end] == '.') fs::remove_all(e.path(), ec);
  }
}

// one task being run: its run, its run folder's id when it started, its stderr, a descriptor
// that becomes readable when it ends (-1 where the kernel has no pidfd_open)
struct Task {
  std::uint64_t run = 0;
  std::uint64_t folder_id = 0;
  fs::path log;
  int pidfd = -1;
};

// sleeps until a child ends, a signal arrives (poll is never restarted after a handler) or the
// progress line is due; without pidfds, a short sleep between polls
void WaitForChildren(const std::map<pid_t, Task>& running) {
  std::vector<pollfd> fds;
  for (const auto& [pid, task] : running) {
    if (task.pidfd < 0) {
      usleep(20000);
      return;
    }
    fds.push_back({task.pidfd, POLLIN, 0});
  }
  poll(fds.data(), fds.size(), 200);
}

}  // namespace

core::Status RunLocal(const SweepLaunch& launch) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return core::Internal("cannot find this program's path: " + ec.message());
  SweepProgress progress(launch.spec.name, launch.runs.size(), launch.quiet);
  std::map<pid_t, Task> running;
  std::size_t next = 0, done = 0, failed = 0;
  bool stop = false;
  while ((next < launch.runs.size() && !stop) || !running.empty()) {
    // keep `jobs` children busy
    while (!stop && !g_interrupted.load() && next < launch.runs.size() &&
           static_cast<int>(running.size()) < launch.jobs) {
      Task task;
      task.run = launch.runs[next];
      const fs::path folder = RunFolder(launch.dir, launch.spec, task.run);
      task.folder_id = FolderId(folder);
      task.log = folder.parent_path() /
                 ("." + folder.filename().string() + ".log." + std::to_string(::getpid()));
      const pid_t pid = SpawnTask(exe, launch.dir, task.run, task.log);
      if (pid < 0) {
        stop = true;
        break;
      }
      task.pidfd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
      running[pid] = std::move(task);
      ++next;
    }
    if (g_interrupted.load()) {
      // SIGTERM to this process alone: pass it on; the terminal's Ctrl-C reached them already
      if (!stop) {
        for (const auto& [pid, run] : running) kill(pid, SIGTERM);
      }
      stop = true;
    }
    if (running.empty()) break;
    // not blocking in waitpid, so that a signal to this process is seen while the children run
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      WaitForChildren(running);
      progress.Update(done, failed);
      continue;
    }
    if (pid < 0) return core::Internal("waiting for the runs failed");
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const Task task = std::move(it->second);
    running.erase(it);
    if (task.pidfd >= 0) close(task.pidfd);
    const bool interrupted = WIFEXITED(status) && WEXITSTATUS(status) == 130;
    if (!interrupted && !(g_interrupted.load() && WIFSIGNALED(status))) {
      ++done;
      const fs::path folder = RunFolder(launch.dir, launch.spec, task.run);
      // whatever the exit code: a run folder not replaced by the task is a lost run
      const bool wrote = FolderId(folder) != task.folder_id && FolderId(folder) != 0;
      if (!wrote) RecordLostRun(folder, status, task.log);
      if (!wrote || !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) ++failed;
    }
    std::error_code ec;
    fs::remove(task.log, ec);
    RemoveTaskTemporaries(launch.dir / "runs",
                          RunFolder(launch.dir, launch.spec, task.run).filename().string(), pid);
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

int RunSweepBatch(const fs::path& dir, const std::vector<std::uint64_t>& runs, int jobs,
                  bool quiet) {
  auto spec = io::ReadSweepJson(io::In(dir, io::kSweepSpecFile));
  if (!spec) return Report(spec.error());
  for (const std::uint64_t run : runs) {
    if (auto s = CheckRunNumber(*spec, run); !s) return Report(s.error());
  }
  SweepLaunch launch;
  launch.dir = dir;
  launch.spec = std::move(spec.value());
  launch.runs = runs;
  launch.jobs = std::max(jobs, 1);
  launch.quiet = quiet;
  // no SweepLock: the tasks of one sweep run side by side; the submitting sweep holds the lock
  if (auto s = RunLocal(launch); !s) {
    const int code = Report(s.error());
    return g_interrupted.load() ? 130 : code;
  }
  for (const std::uint64_t run : runs) {
    if (fs::exists(io::In(RunFolder(dir, launch.spec, run), io::kErrorFile))) return 1;
  }
  return 0;
}

}  // namespace tocsim::app

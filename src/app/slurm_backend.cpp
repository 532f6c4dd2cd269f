#include "app/slurm_backend.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/commands.h"
#include "core/atomic_file.h"

namespace tocsim::app {
namespace {

// the text quoted for a POSIX shell: single quotes, with ' written as '\''
std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

bool AllDigits(std::string_view text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// the number in `text`, or -1 when it is not a plain non-negative integer
long long ToInt(std::string_view text) {
  long long value = -1;
  if (!AllDigits(text)) return -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() ? value : -1;
}

std::vector<std::string_view> Split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(sep, start);
    parts.push_back(text.substr(start, at == std::string_view::npos ? at : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  return text;
}

// squeue states after which a task runs no more; COMPLETED is the only good one
bool IsEnded(std::string_view state) {
  for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED",
                        "BOOT_FAIL", "DEADLINE", "OUT_OF_MEMORY", "REVOKED"}) {
    if (state == s) return true;
  }
  return false;
}

// pending reasons (and held states) that no amount of waiting resolves without a person
bool NeverStarts(std::string_view state, std::string_view reason) {
  if (state == "REQUEUE_HOLD" || state == "SPECIAL_EXIT" || state == "RESV_DEL_HOLD") return true;
  if (state != "PENDING") return false;
  for (const char* r :
       {"DependencyNeverSatisfied", "JobHeldAdmin", "JobHeldUser", "BadConstraints",
        "InvalidAccount", "InvalidQOS", "PartitionTimeLimit", "PartitionNodeLimit"}) {
    if (reason == r) return true;
  }
  return reason.find("held") != std::string_view::npos;  // "launch failed requeued held"
}

CLI::Validator PositiveInteger() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        return ToInt(text) > 0 && ToInt(text) <= 1000000
                   ? std::string()
                   : "must be a positive integer, got '" + text + "'";
      },
      "N");
}

std::string FormatProgress(const ArrayProgress& p, std::size_t total, double elapsed_s) {
  char line[160];
  std::snprintf(line, sizeof(line),
                "slurm: %zu/%zu tasks done, %zu failed, %zu running, %zu pending (%.0f s)",
                p.completed + p.failed, total, p.failed, p.running, p.pending, elapsed_s);
  return line;
}

}  // namespace

std::string CheckTimeLimit(const std::string& text) {
  std::string_view rest = text;
  const std::size_t dash = rest.find('-');
  if (dash != std::string_view::npos) {
    if (ToInt(rest.substr(0, dash)) < 0) return "the days before '-' must be a number";
    rest.remove_prefix(dash + 1);
  }
  const std::vector<std::string_view> parts = Split(rest, ':');
  if (parts.size() != 3) return "expected HH:MM:SS (or D-HH:MM:SS), got '" + text + "'";
  for (std::size_t i = 0; i < 3; ++i) {
    const long long v = ToInt(parts[i]);
    if (v < 0 || (i > 0 && (v > 59 || parts[i].size() != 2))) {
      return "expected HH:MM:SS (or D-HH:MM:SS) with minutes and seconds 00-59, got '" + text + "'";
    }
  }
  if (text == "00:00:00" || text == "0:00:00") return "a time limit must be longer than zero";
  return "";
}

std::string CheckSbatchArg(const std::string& arg) {
  if (arg.size() < 2 || arg[0] != '-') {
    return "expected one sbatch option such as --mem=2G or --account=proj, got '" + arg + "'";
  }
  if (arg.find_first_of("\n\r") != std::string::npos) return "an sbatch option cannot span lines";
  for (const char* owned : {"--array", "-a", "--parsable", "--wrap", "--output", "-o"}) {
    const std::string prefix = owned;
    if (arg == prefix || arg.rfind(prefix + "=", 0) == 0 ||
        (prefix.size() == 2 && arg.rfind(prefix, 0) == 0)) {
      return "'" + arg + "' is set by tocsim itself (" + prefix + ")";
    }
  }
  return "";
}

namespace {

// a value that is one non-empty line of a script, else `why`
CLI::Validator OneLine(const std::string& why, const std::string& name) {
  return CLI::Validator(
      [why](std::string& text) {
        return text.empty() || text.find_first_of("\n\r") != std::string::npos ? why
                                                                               : std::string();
      },
      name);
}

}  // namespace

void AddSlurmFlags(CLI::App& sweep, SlurmOptions* options) {
  const auto time_check = CLI::Validator(CheckTimeLimit, "HH:MM:SS");
  const auto arg_check = CLI::Validator(CheckSbatchArg, "SBATCH-OPTION");
  sweep.add_option("--partition", options->partition, "slurm: the partition (queue) to submit to")
      ->check(CLI::Validator(
          [](std::string& p) {
            return p.empty() || p.find_first_of(" \t\n,") != std::string::npos
                       ? std::string("expected one partition name, got '" + p + "'")
                       : std::string();
          },
          "NAME"));
  sweep.add_option("--time", options->time_limit, "slurm: time limit of each task, HH:MM:SS")
      ->check(time_check);
  sweep
      .add_option("--max-parallel", options->max_parallel,
                  "slurm: at most this many tasks run at once (the array's %M)")
      ->check(PositiveInteger());
  sweep
      .add_option("--sbatch-arg", options->sbatch_args,
                  "slurm: one more sbatch option, such as --mem=2G (repeatable)")
      ->check(arg_check)
      ->allow_extra_args(false);
  sweep.add_flag(
      "--no-wait", [options](std::int64_t) { options->wait = false; },
      "slurm: return once the array is submitted; gather later with --gather DIR");
  sweep
      .add_option("--wait-timeout", options->wait_timeout_s,
                  "slurm: stop waiting after this many seconds (the jobs go on); default 86400")
      ->check(Positive());
  sweep
      .add_option("--runs-per-task", options->runs_per_task,
                  "slurm: runs each array task does (default 1); short runs batched pay the "
                  "scheduler once per batch")
      ->check(PositiveInteger());
  sweep
      .add_option("--task-time", options->task_time_s,
                  "slurm: batch runs so that each task takes about this many seconds, from the "
                  "measured wall time of a run (the sweep's finished runs, or one run here first)")
      ->check(Positive())
      ->excludes("--runs-per-task");
  sweep
      .add_option("--cpus-per-task", options->cpus_per_task,
                  "slurm: cores each task asks for; its batch runs that many runs at once "
                  "(default 1)")
      ->check(PositiveInteger());
  sweep
      .add_option("--setup", options->setup,
                  "slurm: a shell line each task runs before tocsim, such as 'module load gcc' "
                  "(repeatable)")
      ->check(OneLine("a --setup line cannot hold a line break", "SHELL-LINE"))
      ->allow_extra_args(false);
  sweep
      .add_option("--container", options->container,
                  "slurm: an Apptainer image (.sif) the tasks run `tocsim` in, with the sweep "
                  "folder bound")
      ->check(OneLine("expected the path of an Apptainer image", "IMAGE"));
}

std::filesystem::path SlurmDir(const std::filesystem::path& sweep_dir) {
  return sweep_dir / "slurm";
}

int RunsPerTask(double task_time_s, double run_cost_s, int cpus_per_task, std::size_t runs) {
  const double cost = std::max(run_cost_s, 1e-6);
  const double k = std::floor(task_time_s * std::max(cpus_per_task, 1) / cost);
  const double most = static_cast<double>(std::max<std::size_t>(runs, 1));
  return static_cast<int>(std::clamp(k, 1.0, std::min(most, 1e9)));
}

std::vector<std::vector<std::size_t>> BatchRuns(const std::vector<std::size_t>& runs,
                                                int runs_per_task) {
  const std::size_t k = static_cast<std::size_t>(std::max(runs_per_task, 1));
  std::vector<std::vector<std::size_t>> batches;
  for (std::size_t i = 0; i < runs.size(); i += k) {
    batches.emplace_back(runs.begin() + static_cast<std::ptrdiff_t>(i),
                         runs.begin() + static_cast<std::ptrdiff_t>(std::min(i + k, runs.size())));
  }
  return batches;
}

std::string TaskMap(const std::vector<std::vector<std::size_t>>& batches) {
  std::string text;
  for (const std::vector<std::size_t>& batch : batches) {
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (i > 0) text += ' ';
      text += std::to_string(batch[i]);
    }
    text += "\n";
  }
  return text;
}

std::string JobName(const std::string& name) {
  std::string out;
  for (const char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '_' || c == '.';
    out += plain ? c : '_';
  }
  return out.substr(0, 128);
}

std::string OutputPattern(const std::filesystem::path& sweep_dir) {
  // '%' in the folder would be one of sbatch's filename patterns: "%%" is a literal one
  std::string dir;
  for (const char c : (SlurmDir(sweep_dir) / "logs").string())
    dir += c == '%' ? "%%" : std::string(1, c);
  return dir + "/%A_%a.out";
}

std::string CheckSlurmPath(const std::filesystem::path& sweep_dir) {
  const std::string text = sweep_dir.string();
  if (text.find('\\') != std::string::npos) {
    return "the sweep folder " + text +
           " holds a backslash, which turns off sbatch's %A_%a log names; choose another --out";
  }
  if (text.find_first_of("\n\r") != std::string::npos) {
    return "the sweep folder's path holds a line break; choose another --out";
  }
  return "";
}

std::string ArrayScript(const ArrayJob& job, const SlurmOptions& options, std::size_t array_size) {
  const std::filesystem::path dir = SlurmDir(job.sweep_dir);
  std::string array = "0-" + std::to_string(array_size - 1);
  if (options.max_parallel > 0) array += "%" + std::to_string(options.max_parallel);
  // the job name and the log path are given on sbatch's command line (SbatchCommand), where a
  // space or a quote in them needs no #SBATCH-line quoting
  std::string s = "#!/bin/bash\n";
  s += "# Written by `tocsim sweep --backend slurm`: one array task per batch of runs not yet "
       "done.\n";
  s += "# Resubmit by hand with: sbatch " + ShellQuote("--job-name=" + JobName(job.name)) + " " +
       ShellQuote("--output=" + OutputPattern(job.sweep_dir)) + " " +
       ShellQuote((dir / "array.sbatch").string()) + "\n";
  s += "#SBATCH --array=" + array + "\n";
  s +=
      "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(options.cpus_per_task) + "\n";
  if (!options.partition.empty()) s += "#SBATCH --partition=" + options.partition + "\n";
  if (!options.time_limit.empty()) s += "#SBATCH --time=" + options.time_limit + "\n";
  for (const std::string& arg : options.sbatch_args) s += "#SBATCH " + arg + "\n";
  s += "set -euo pipefail\n";
  s += "# line offset + SLURM_ARRAY_TASK_ID of the task map (0-based) holds this task's runs\n";
  s += "offset=${1:-0}\n";
  s += "runs=$(sed -n \"$((offset + SLURM_ARRAY_TASK_ID + 1))p\" " +
       ShellQuote((dir / "tasks.txt").string()) + ")\n";
  s += "[ -n \"$runs\" ] || { echo \"no run for task $SLURM_ARRAY_TASK_ID\" >&2; exit 2; }\n";
  if (!options.setup.empty()) {
    // unset variables allowed while they run: environment-module scripts read some
    s += "# --setup\nset +u\n";
    for (const std::string& line : options.setup) s += line + "\n";
    s += "set -u\n";
  }
  // the run numbers are split into words on purpose: one --task value each
  std::string command = " sweep " + ShellQuote(job.sweep_dir.string()) + " --task $runs";
  if (options.cpus_per_task > 1) command += " -j " + std::to_string(options.cpus_per_task);
  if (options.container.empty()) {
    s += "exec " + ShellQuote(job.tocsim.string()) + command + "\n";
  } else {
    // the image's own tocsim; the sweep folder is bound at the same path, so its run folders land
    // where the gather reads them. The world and robot files must be visible in the container at
    // their own paths too (Apptainer binds $HOME and the working folder; APPTAINER_BINDPATH more)
    s += "exec apptainer exec --bind " + ShellQuote(job.sweep_dir.string()) + " " +
         ShellQuote(options.container) + " tocsim" + command + "\n";
  }
  return s;
}

std::vector<ArrayChunk> SplitIntoArrays(std::size_t task_count, std::size_t max_array_size) {
  std::vector<ArrayChunk> chunks;
  const std::size_t size = std::max<std::size_t>(max_array_size, 1);
  for (std::size_t offset = 0; offset < task_count; offset += size) {
    chunks.push_back({offset, std::min(size, task_count - offset)});
  }
  return chunks;
}

std::vector<std::string> SbatchCommand(const ArrayJob& job, const std::filesystem::path& script,
                                       const ArrayChunk& chunk, const SlurmOptions& options,
                                       const std::string& after_job) {
  std::string array = "--array=0-" + std::to_string(chunk.count - 1);
  if (options.max_parallel > 0) array += "%" + std::to_string(options.max_parallel);
  std::vector<std::string> argv = {"sbatch", "--parsable", array, "--job-name=" + JobName(job.name),
                                   "--output=" + OutputPattern(job.sweep_dir)};
  if (!after_job.empty()) argv.push_back("--dependency=afterany:" + after_job);
  argv.push_back(script.string());
  argv.push_back(std::to_string(chunk.offset));
  return argv;
}

core::Result<std::string> ParseJobId(std::string_view sbatch_output) {
  // the last non-empty line: sbatch may print warnings first
  std::string_view last;
  for (const std::string_view line : Split(sbatch_output, '\n')) {
    if (!Trim(line).empty()) last = Trim(line);
  }
  const std::string_view id = last.substr(0, last.find(';'));
  if (!AllDigits(id)) {
    return core::Internal("sbatch --parsable printed no job id: '" + std::string(last) + "'");
  }
  return std::string(id);
}

std::size_t ParseMaxArraySize(std::string_view scontrol_output, std::size_t fallback) {
  for (const std::string_view line : Split(scontrol_output, '\n')) {
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos || Trim(line.substr(0, eq)) != "MaxArraySize") continue;
    const long long v = ToInt(Trim(line.substr(eq + 1)));
    if (v > 0) return static_cast<std::size_t>(v);
  }
  return fallback;
}

std::size_t TasksInJobId(std::string_view job_id) {
  const std::size_t open = job_id.find('[');
  if (open == std::string_view::npos) return 1;
  std::string_view ranges = job_id.substr(open + 1);
  ranges = ranges.substr(0, ranges.find_first_of("%]"));
  std::size_t count = 0;
  for (const std::string_view range : Split(ranges, ',')) {
    const std::size_t dash = range.find('-');
    const long long lo = ToInt(range.substr(0, dash));
    const long long hi = dash == std::string_view::npos ? lo : ToInt(range.substr(dash + 1));
    if (lo >= 0 && hi >= lo) count += static_cast<std::size_t>(hi - lo + 1);
  }
  return std::max<std::size_t>(count, 1);
}

ArrayProgress ParseSqueue(std::string_view squeue_output) {
  ArrayProgress p;
  for (const std::string_view raw : Split(squeue_output, '\n')) {
    const std::vector<std::string_view> f = Split(Trim(raw), '|');
    if (f.size() < 2) continue;
    const std::string_view state = Trim(f[1]);
    const std::string_view reason = f.size() > 2 ? Trim(f[2]) : std::string_view();
    const std::size_t n = TasksInJobId(Trim(f[0]));
    if (state == "COMPLETED") {
      p.completed += n;
    } else if (IsEnded(state)) {
      p.failed += n;
      const std::string_view id = Trim(f[0]);
      const std::size_t underscore = id.find('_');
      if (underscore != std::string_view::npos && ToInt(id.substr(underscore + 1)) >= 0) {
        p.failed_tasks.push_back({std::string(id.substr(0, underscore)),
                                  static_cast<std::size_t>(ToInt(id.substr(underscore + 1))),
                                  std::string(state), std::string(reason)});
      }
    } else if (state == "PENDING") {
      p.pending += n;
    } else {
      p.running += n;
    }
    if (NeverStarts(state, reason)) {
      p.stuck.push_back(std::string(Trim(f[0])) + ": " + std::string(state) + " (" +
                        std::string(reason) + ")");
    }
  }
  return p;
}

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  for (const std::string_view dir : Split(path, ':')) {
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate))
      return true;
  }
  return false;
}

core::Status CheckSbatch() {
  if (OnPath("sbatch")) return core::Ok{};
  return core::BadInput("", 0, "--backend slurm",
                        "sbatch is not on PATH: run on a Slurm login node, or start a cluster here "
                        "with scripts/slurm-local.sh start STATE_DIR");
}

ProgramOutput RunProgramCaptured(const std::vector<std::string>& argv_text) {
  ProgramOutput result;
  std::vector<std::string> args = argv_text;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) return result;
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return result;
  }
  if (pid == 0) {
    // child: only async-signal-safe calls until exec
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    const int null_in = open("/dev/null", O_RDONLY);
    if (null_in >= 0) dup2(null_in, STDIN_FILENO);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  char buf[4096];
  while (true) {
    const ssize_t got = read(fds[0], buf, sizeof(buf));
    if (got > 0) {
      result.output.append(buf, static_cast<std::size_t>(got));
    } else if (got == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return result;
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

core::Result<std::vector<std::string>> SubmitArray(const ArrayJob& job,
                                                   const std::vector<std::size_t>& runs,
                                                   const SlurmOptions& options) {
  const std::filesystem::path dir = SlurmDir(job.sweep_dir);
  if (const std::string why = CheckSlurmPath(job.sweep_dir); !why.empty())
    return core::BadInput("", 0, "--out", why);
  if (!options.container.empty() &&
      job.sweep_dir.string().find_first_of(",:") != std::string::npos) {
    return core::BadInput("", 0, "--out",
                          "the sweep folder " + job.sweep_dir.string() +
                              " holds a ',' or ':', which apptainer --bind reads as a separator; "
                              "choose another --out for --container");
  }
  std::error_code ec;
  std::filesystem::create_directories(dir / "logs", ec);
  if (ec) return core::Internal("cannot create " + (dir / "logs").string() + ": " + ec.message());
  const std::vector<std::vector<std::size_t>> batches = BatchRuns(runs, options.runs_per_task);
  const std::vector<ArrayChunk> chunks = SplitIntoArrays(batches.size(), job.max_array_size);
  const std::size_t largest = chunks.empty() ? 1 : chunks.front().count;
  for (const auto& [name, text] : {std::pair{"tasks.txt", TaskMap(batches)},
                                   std::pair{"array.sbatch", ArrayScript(job, options, largest)}}) {
    if (core::Status s = core::WriteFileAtomically(dir / name, text); !s) return s.error();
  }
  std::vector<std::string> job_ids;
  for (const ArrayChunk& chunk : chunks) {
    const std::string after = job_ids.empty() ? std::string() : job_ids.back();
    const ProgramOutput out =
        RunProgramCaptured(SbatchCommand(job, dir / "array.sbatch", chunk, options, after));
    if (out.exit_code != 0) {
      core::Diagnostic d =
          core::BadInput("", 0, "--backend slurm",
                         "sbatch refused the job array: " + std::string(Trim(out.output)));
      if (!job_ids.empty()) d.message += " (arrays already submitted: " + job_ids.front() + "...)";
      return d;
    }
    core::Result<std::string> id = ParseJobId(out.output);
    if (!id) return id.error();
    job_ids.push_back(*id);
    // after each array, so that a later refusal leaves the ids already submitted on record
    std::string ids_text;
    for (const std::string& submitted : job_ids) ids_text += submitted + "\n";
    if (core::Status s = core::WriteFileAtomically(dir / "job_ids.txt", ids_text); !s)
      return s.error();
  }
  return job_ids;
}

namespace {

// the tasks of one array, polled; false when squeue could not be asked (not a purged job)
bool PollArray(const std::string& job_id, ArrayProgress* progress, bool* gone, std::string* error) {
  const ProgramOutput out = RunProgramCaptured(
      {"squeue", "--noheader", "--states=all", "--jobs=" + job_id, "--format=%i|%T|%r"});
  // a finished array the controller has already purged: squeue no longer knows its id
  *gone = out.exit_code != 0 && out.output.find("Invalid job id") != std::string::npos;
  if (out.exit_code != 0 && !*gone) {
    *error = std::string(Trim(out.output));
    return false;
  }
  if (!*gone) *progress = ParseSqueue(out.output);
  return true;
}

ArrayProgress Sum(const std::vector<ArrayProgress>& parts) {
  ArrayProgress total;
  for (const ArrayProgress& p : parts) {
    total.pending += p.pending;
    total.running += p.running;
    total.completed += p.completed;
    total.failed += p.failed;
    total.stuck.insert(total.stuck.end(), p.stuck.begin(), p.stuck.end());
    total.failed_tasks.insert(total.failed_tasks.end(), p.failed_tasks.begin(),
                              p.failed_tasks.end());
  }
  return total;
}

// the wait's progress: rewritten in place on a terminal; into a file or a pipe, one line each time
// the counts change (at most one a minute while they do not), never a line of carriage returns
class ProgressLine {
 public:
  ProgressLine() : tty_(isatty(STDERR_FILENO) != 0) {}
  void Show(const ArrayProgress& p, std::size_t total, double elapsed_s, bool last) {
    const std::string counts = FormatProgress(p, total, 0.0);
    if (!tty_ && !last && counts == counts_ && elapsed_s - printed_s_ < 60.0) return;
    counts_ = counts;
    printed_s_ = elapsed_s;
    const std::string text = FormatProgress(p, total, elapsed_s);
    std::fprintf(stderr, tty_ ? "\r%s   " : "%s\n", text.c_str());
    shown_ = true;
  }
  // ends the line on a terminal
  void End() {
    if (tty_ && shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  bool tty_;
  bool shown_ = false;
  std::string counts_;
  double printed_s_ = -1e9;
};

}  // namespace

core::Result<ArrayProgress> WaitForArrays(const std::vector<std::string>& job_ids,
                                          std::size_t task_count, const SlurmOptions& options,
                                          bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<ArrayProgress> last(job_ids.size());
  std::vector<bool> ended(job_ids.size(), false);
  double interval_s = 0.5;  // grows to 10 s, so a long array costs the controller little
  int failures_in_a_row = 0;
  ProgressLine line;
  while (true) {
    // poll each array still going; an ended (or purged) one keeps its last counts
    std::string error;
    for (std::size_t i = 0; i < job_ids.size(); ++i) {
      if (ended[i]) continue;
      bool gone = false;
      if (!PollArray(job_ids[i], &last[i], &gone, &error)) continue;
      if (gone) {
        last[i].completed += last[i].pending + last[i].running;  // ended unseen: the gather tells
        last[i].pending = last[i].running = 0;
      }
      ended[i] = gone || (last[i].pending == 0 && last[i].running == 0);
    }
    failures_in_a_row = error.empty() ? 0 : failures_in_a_row + 1;
    const ArrayProgress progress = Sum(last);
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool all_ended = std::all_of(ended.begin(), ended.end(), [](bool e) { return e; });
    if (!quiet) line.Show(progress, task_count, elapsed_s, all_ended || !progress.stuck.empty());
    if (all_ended || !progress.stuck.empty()) {
      line.End();
      return progress;
    }
    if (failures_in_a_row >= 10) {
      line.End();
      return core::Internal("squeue keeps failing: " + error);
    }
    if (elapsed_s > options.wait_timeout_s) {
      line.End();
      return core::Internal("gave up waiting after " +
                            std::to_string(static_cast<long>(elapsed_s)) +
                            " s (--wait-timeout); the jobs go on (" + job_ids.front() + "...)");
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(interval_s));
    interval_s = std::min(interval_s * 1.5, 10.0);
  }
}

std::filesystem::path ThisBinary() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path("tocsim") : self;
}

}  // namespace tocsim::app

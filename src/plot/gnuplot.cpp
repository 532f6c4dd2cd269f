#include "plot/gnuplot.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_file.h"
#include "core/check.h"
#include "io/trace_writer.h"

namespace tocsim::plot {
namespace {

// runs `program args...` in `cwd` with stdout and stderr sent to `log`; returns the exit status,
// or -1 when it could not be started or was killed by a signal
int RunProgram(const std::filesystem::path& program, const std::vector<std::string>& args,
               const std::filesystem::path& cwd, const std::filesystem::path& log) {
  std::vector<std::string> argv_text = {program.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd_text = cwd.string();
  const std::string log_text = log.string();

  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    // child: only async-signal-safe calls until exec
    const int fd = open(log_text.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    const int null_in = open("/dev/null", O_RDONLY);
    if (null_in >= 0) dup2(null_in, STDIN_FILENO);
    if (chdir(cwd_text.c_str()) != 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// the script's first lines: pngcairo when this gnuplot has it (gnuplot-nox does), else libgd png
std::string Preamble(const Figure& figure, const PlotOptions& options) {
  const std::string size =
      std::to_string(options.width_px) + "," + std::to_string(options.height_px);
  std::string s;
  s += "# " + figure.name + ".png, written by `tocsim plot`. Re-make it with: gnuplot " +
       figure.name + ".gp (from this folder)\n";
  s += "if (!exists(\"outfile\")) outfile = " + Quote("../" + figure.name + ".png") + "\n";
  s += "set encoding utf8\n";
  s += "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {\n";
  s += "  set terminal pngcairo size " + size + " enhanced font \"Sans,10\" linewidth 1.5\n";
  s += "} else {\n";
  s += "  set terminal png size " + size + " enhanced\n";
  s += "}\n";
  s += "set output outfile\n";
  s += "set datafile missing \"NaN\"\n";
  return s;
}

}  // namespace

std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string Num(double value) {
  if (std::isnan(value)) return "NaN";
  std::string out;
  io::AppendNumber(&out, value);
  if (out == "inf") return "1e308";
  if (out == "-inf") return "-1e308";
  return out;
}

core::Result<std::filesystem::path> FindGnuplot(const std::string& program) {
  const auto missing = [&program](const std::string& where) {
    return core::Internal("gnuplot (`" + program + "`) was not found " + where +
                          "; `tocsim plot` needs it: install the Debian package gnuplot-nox "
                          "(sudo apt-get install gnuplot-nox, or scripts/install-deps.sh)");
  };
  if (program.find('/') != std::string::npos) {
    if (access(program.c_str(), X_OK) == 0) return std::filesystem::absolute(program);
    return missing("at that path");
  }
  const char* path_env = std::getenv("PATH");
  std::stringstream dirs(path_env ? path_env : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / program;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return missing("on PATH");
}

core::Result<std::filesystem::path> Render(const Figure& figure,
                                           const std::filesystem::path& out_dir,
                                           const PlotOptions& options) {
  TOCSIM_CHECK(!figure.name.empty());
  auto gnuplot = FindGnuplot(options.gnuplot);
  if (!gnuplot) return gnuplot.error();

  // the script and its data, kept next to the PNG so anyone can re-make or restyle it
  const std::filesystem::path script_dir = out_dir / "gnuplot";
  std::error_code ec;
  std::filesystem::create_directories(script_dir, ec);
  if (ec) {
    // an --out that cannot be a folder (under a file, a read-only place): the user's to change,
    // as for `tocsim run --out`
    return core::BadInput(
        "", 0, "--out",
        "cannot create the plot folder " + script_dir.string() + ": " + ec.message());
  }
  for (const auto& [name, contents] : figure.data_files) {
    if (auto s = core::WriteFileAtomically(script_dir / name, contents); !s) return s.error();
  }
  const std::string script_name = figure.name + ".gp";
  const std::string script = Preamble(figure, options) + figure.body + "unset output\n";
  if (auto s = core::WriteFileAtomically(script_dir / script_name, script); !s) return s.error();

  // gnuplot draws to a temporary name; only a complete, non-empty PNG is renamed into place
  const std::string pid = std::to_string(getpid());
  const std::filesystem::path png = out_dir / (figure.name + ".png");
  const std::filesystem::path tmp_png =
      std::filesystem::absolute(out_dir) / (figure.name + ".png.tmp." + pid);
  const std::filesystem::path log =
      std::filesystem::absolute(script_dir) / (figure.name + ".log.tmp." + pid);
  const int status = RunProgram(*gnuplot, {"-e", "outfile=" + Quote(tmp_png.string()), script_name},
                                std::filesystem::absolute(script_dir), log);
  const std::string log_text = ReadText(log);
  std::filesystem::remove(log, ec);
  const auto size = std::filesystem::file_size(tmp_png, ec);
  if (status != 0 || ec || size == 0) {
    std::filesystem::remove(tmp_png, ec);
    return core::Internal("gnuplot failed on " + (script_dir / script_name).string() +
                          " (exit status " + std::to_string(status) +
                          "): " + (log_text.empty() ? std::string("no message") : log_text));
  }
  std::filesystem::rename(tmp_png, png, ec);
  if (ec) {
    std::filesystem::remove(tmp_png, ec);
    return core::Internal("cannot rename the plot into place at " + png.string() + ": " +
                          ec.message());
  }
  return png;
}

}  // namespace tocsim::plot

#include "view/run_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "io/run_folder.h"
#include "io/urdf_reader.h"

namespace tocsim::view {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

core::Diagnostic Bad(const io::Summary& s, const std::string& key, const std::string& what) {
  return core::BadInput(s.file(), 0, key, what);
}

// a list of robot indices, each a whole number in 0..n-1
core::Result<std::vector<int>> Robots(const io::Summary& s, const std::vector<double>& v,
                                      const std::string& key, int n) {
  std::vector<int> out;
  for (const double x : v) {
    if (!(x >= 0 && x < n && x == std::floor(x))) {
      return Bad(
          s, key,
          "names robot " + std::to_string(x) + ", the run has " + std::to_string(n) + " robots");
    }
    out.push_back(static_cast<int>(x));
  }
  return out;
}

// graph.pinned and graph.edges; an edge linked both ways is kept once
core::Status ReadGraph(const io::Summary& s, RunFolderData* run) {
  auto pinned = s.Numbers("graph.pinned");
  if (!pinned) return pinned.error();
  auto p = Robots(s, *pinned, "graph.pinned", run->n_robots);
  if (!p) return p.error();
  run->pinned = std::move(*p);
  auto edges = s.Pairs("graph.edges");
  if (!edges) return edges.error();
  std::set<std::array<int, 2>> seen;
  for (const auto& e : *edges) {
    auto ab = Robots(s, {e[0], e[1]}, "graph.edges", run->n_robots);
    if (!ab) return ab.error();
    const int a = (*ab)[0], b = (*ab)[1];
    if (seen.insert({std::min(a, b), std::max(a, b)}).second) run->edges.push_back({a, b});
  }
  return core::Ok{};
}

// the reference: its schedule when the summary has one, else the constant wheel speeds
core::Status ReadReference(const io::Summary& s, RunFolderData* run) {
  auto q = s.Numbers("reference_wheel_speeds");
  if (!q) return q.error();
  if (q->size() != 2) {
    return Bad(s, "reference_wheel_speeds", "must be two numbers (right, left, rad/s)");
  }
  auto rows = s.Rows("reference_schedule", {"t", "wR", "wL"});
  if (!rows) return rows.error();
  for (const auto& r : *rows) run->schedule.push_back({r[0], r[1], r[2]});
  if (run->schedule.empty()) run->schedule.push_back({0.0, (*q)[0], (*q)[1]});
  return core::Ok{};
}

// the formation block: the settle band and one slot offset per robot
core::Status ReadFormation(const io::Summary& s, RunFolderData* run) {
  if (!s.Has("formation.tol")) return core::Ok{};
  auto offsets = s.Pairs("formation.offsets");
  if (!offsets) return offsets.error();
  if (offsets->size() != static_cast<std::size_t>(run->n_robots)) {
    return Bad(s, "formation.offsets", "must list one [forward, left] per robot");
  }
  run->offsets = std::move(*offsets);
  run->formation = true;
  run->formation_tol_m = *s.Number("formation.tol");
  return core::Ok{};
}

core::Status ReadSummaryFields(const io::Summary& s, RunFolderData* run) {
  for (const char* key : {"world", "engine", "law"}) {
    if (auto t = s.RequireText(key); !t) return t.error();
  }
  auto n = s.RequireNumber("n_robots");
  if (!n) return n.error();
  if (*n < 1 || *n != std::floor(*n) || *n > 1e7) {
    return Bad(s, "n_robots", "must be a positive whole number");
  }
  run->n_robots = static_cast<int>(*n);
  auto tau_max = s.RequireNumber("tau_max");
  if (!tau_max) return tau_max.error();
  if (!(*tau_max > 0)) return Bad(s, "tau_max", "must be positive");
  run->tau_max_Nm = *tau_max;
  if (s.Has("wheel_radius_scale")) {
    auto scale = s.Numbers("wheel_radius_scale");
    if (!scale || scale->size() != static_cast<std::size_t>(run->n_robots)) {
      return Bad(s, "wheel_radius_scale", "must be a list of one number per robot");
    }
    run->speed_scale = *scale;
  }
  for (const char* key : {"dt", "E0", "tol"}) {
    if (auto x = s.RequireNumber(key); !x) return x.error();
  }
  if (auto st = ReadGraph(s, run); !st) return st;
  if (auto st = ReadReference(s, run); !st) return st;
  return ReadFormation(s, run);
}

core::Status ReadRobot(const io::Summary& s, RunFolderData* run) {
  auto robot_file = s.RequireText("robot_file");
  if (!robot_file) return robot_file.error();
  auto wheels = s.Texts("wheel_joints");
  if (!wheels) return wheels.error();
  if (wheels->size() != 2) {
    return Bad(s, "wheel_joints", "must be the two wheel joints' names [left, right]");
  }
  const fs::path urdf = run->dir / *robot_file;
  auto robot = io::ReadUrdfFile(urdf.string(), urdf.string(), (*wheels)[0], (*wheels)[1]);
  if (!robot) return robot.error();
  run->robot = std::move(*robot);
  return core::Ok{};
}

// every tick lists robots 0..n-1 at one time, and time moves forward
core::Status CheckTicks(RunFolderData* run) {
  const io::CsvTable& T = run->trace;
  const int n = run->n_robots;
  const std::string file = T.file();
  if (T.rows() == 0) return core::BadInput(file, 0, "", "the trace has no rows");
  if (T.rows() % n != 0) {
    return core::BadInput(file, T.line_of_row(T.rows() - 1), "",
                          std::to_string(T.rows()) + " rows do not make whole ticks of " +
                              std::to_string(n) + " robots (truncated?)");
  }
  const auto& t = T.column("t");
  const auto& robot = T.column("robot");
  run->ticks = T.rows() / n;
  for (std::size_t k = 0; k < run->ticks; ++k) {
    for (int i = 0; i < n; ++i) {
      const std::size_t row = k * n + i;
      if (robot[row] != i || t[row] != t[k * n]) {
        return core::BadInput(file, T.line_of_row(row), "",
                              "expected robot " + std::to_string(i) +
                                  " at t = " + std::to_string(t[k * n]) + " (summary.json has " +
                                  std::to_string(n) + " robots)");
      }
    }
    if (!std::isfinite(t[k * n]) || (k > 0 && !(t[k * n] > t[(k - 1) * n]))) {
      return core::BadInput(file, T.line_of_row(k * n), "column t", "time does not increase");
    }
  }
  return core::Ok{};
}

// a finished run's trace ends at its last tick: one that ends early was cut short
core::Status CheckLength(const io::Summary& s, const RunFolderData& run) {
  const auto ticks = s.Number("ticks");
  const auto dt = s.Number("dt");
  if (s.Has("anomaly") || !ticks || !dt) return core::Ok{};
  const double t_end = *ticks * *dt;
  const double t_last = run.t(run.ticks - 1);
  if (std::abs(t_last - t_end) <= 1e-9 * std::max(1.0, t_end)) return core::Ok{};
  return core::BadInput(run.trace.file(), run.trace.line_of_row(run.trace.rows() - 1), "",
                        "the trace ends at t = " + std::to_string(t_last) + " s but " +
                            fs::path(s.file()).filename().string() + " says the run lasted " +
                            std::to_string(t_end) + " s (truncated?)");
}

}  // namespace

std::array<double, 2> RunFolderData::ReferenceAt(double t_s) const {
  std::array<double, 2> q{schedule.front()[1], schedule.front()[2]};
  for (const auto& seg : schedule) {
    if (seg[0] <= t_s) q = {seg[1], seg[2]};
  }
  return q;
}

core::Result<RunFolderData> ReadRunFolder(const fs::path& dir) {
  RunFolderData run;
  run.dir = dir;
  auto summary = io::Summary::Read(dir);
  if (!summary) return summary.error();
  run.summary = json::parse(summary->text());
  if (auto s = ReadSummaryFields(*summary, &run); !s) return s.error();
  if (auto s = ReadRobot(*summary, &run); !s) return s.error();
  auto trace = io::ReadTrace(io::TraceIn(dir));
  if (!trace) return trace.error();
  run.trace = std::move(*trace);
  if (auto s = CheckTicks(&run); !s) return s.error();
  if (auto s = CheckLength(*summary, run); !s) return s.error();
  if (run.formation) {
    for (const char* c : {"sx", "sy", "syaw", "wR_ref", "wL_ref"}) {
      if (!run.trace.has(c)) {
        return core::BadInput(
            run.trace.file(), 1, "",
            std::string("the summary has a formation but the trace has no ") + c + " column");
      }
    }
  }
  return run;
}

}  // namespace tocsim::view

#include "view/run_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "io/urdf_reader.h"

namespace tocsim::view {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// the 1-based line of byte `pos` of `text`, for a JSON parse error
int LineOf(const std::string& text, std::size_t pos) {
  pos = std::min(pos, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

core::Result<json> ReadJsonObject(const fs::path& path, const std::string& what) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::BadInput(file, 0, "", "cannot open " + what + " for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  try {
    json j = json::parse(text);
    if (!j.is_object()) return core::BadInput(file, 1, "", what + " is not a JSON object");
    return j;
  } catch (const json::parse_error& e) {
    return core::BadInput(file, LineOf(text, e.byte == 0 ? 0 : e.byte - 1), "",
                          "not valid JSON (truncated or corrupt?): " + std::string(e.what()));
  }
}

// typed fields of summary.json, each failure naming the key
struct Fields {
  const json& j;
  std::string file;

  core::Result<double> Number(const std::string& key) const {
    if (!j.contains(key)) return core::BadInput(file, 0, key, "missing from the summary");
    if (!j.at(key).is_number()) return core::BadInput(file, 0, key, "must be a number");
    return j.at(key).get<double>();
  }
  core::Result<std::string> Text(const std::string& key) const {
    if (!j.contains(key) || !j.at(key).is_string()) {
      return core::BadInput(file, 0, key, "missing from the summary or not a string");
    }
    return j.at(key).get<std::string>();
  }
  core::Diagnostic Bad(const std::string& key, const std::string& what) const {
    return core::BadInput(file, 0, key, what);
  }
};

bool IsIndex(const json& v, int n) {
  return v.is_number_integer() && v.get<long long>() >= 0 && v.get<long long>() < n;
}

// graph.pinned and graph.edges, every robot in 0..n-1; an edge linked both ways is kept once
core::Status ReadGraph(const Fields& f, RunFolderData* run) {
  const json& j = f.j;
  if (!j.contains("graph") || !j.at("graph").is_object()) {
    return f.Bad("graph", "missing from the summary");
  }
  const json& g = j.at("graph");
  if (!g.contains("pinned") || !g.at("pinned").is_array()) {
    return f.Bad("graph.pinned", "must be a list of robots");
  }
  for (const json& p : g.at("pinned")) {
    if (!IsIndex(p, run->n_robots)) return f.Bad("graph.pinned", "names a robot the run lacks");
    run->pinned.push_back(p.get<int>());
  }
  std::set<std::array<int, 2>> seen;
  if (g.contains("edges")) {
    if (!g.at("edges").is_array()) return f.Bad("graph.edges", "must be a list of [i, j]");
    for (const json& e : g.at("edges")) {
      if (!e.is_array() || e.size() != 2 || !IsIndex(e[0], run->n_robots) ||
          !IsIndex(e[1], run->n_robots)) {
        return f.Bad("graph.edges",
                     "each edge must be [i, j] with robots of the run, got " + e.dump());
      }
      const int a = e[0].get<int>(), b = e[1].get<int>();
      if (seen.insert({std::min(a, b), std::max(a, b)}).second) run->edges.push_back({a, b});
    }
  }
  return core::Ok{};
}

// the reference: its schedule when the summary has one, else the constant wheel speeds
core::Status ReadReference(const Fields& f, RunFolderData* run) {
  const json& j = f.j;
  const json* q = j.contains("reference_wheel_speeds") ? &j.at("reference_wheel_speeds") : nullptr;
  if (!q || !q->is_array() || q->size() != 2 || !(*q)[0].is_number() || !(*q)[1].is_number()) {
    return f.Bad("reference_wheel_speeds", "must be a list of two numbers (right, left, rad/s)");
  }
  run->schedule.push_back({0.0, (*q)[0].get<double>(), (*q)[1].get<double>()});
  if (j.contains("reference_schedule") && j.at("reference_schedule").is_array() &&
      !j.at("reference_schedule").empty()) {
    run->schedule.clear();
    for (const json& seg : j.at("reference_schedule")) {
      if (!seg.is_object() || !seg.contains("t") || !seg.contains("wR") || !seg.contains("wL") ||
          !seg.at("t").is_number() || !seg.at("wR").is_number() || !seg.at("wL").is_number()) {
        return f.Bad("reference_schedule", "each entry needs numbers t, wR, wL");
      }
      run->schedule.push_back(
          {seg.at("t").get<double>(), seg.at("wR").get<double>(), seg.at("wL").get<double>()});
    }
  }
  return core::Ok{};
}

// the formation block: the settle band and one slot offset per robot
core::Status ReadFormation(const Fields& f, RunFolderData* run) {
  if (!f.j.contains("formation") || f.j.at("formation").is_null()) return core::Ok{};
  const json& fj = f.j.at("formation");
  if (!fj.is_object()) return f.Bad("formation", "must be an object or null");
  if (!fj.contains("tol") || !fj.at("tol").is_number()) {
    return f.Bad("formation.tol", "must be a number");
  }
  if (!fj.contains("offsets") || !fj.at("offsets").is_array() ||
      fj.at("offsets").size() != static_cast<std::size_t>(run->n_robots)) {
    return f.Bad("formation.offsets", "must list one [forward, left] per robot");
  }
  for (const json& d : fj.at("offsets")) {
    if (!d.is_array() || d.size() != 2 || !d[0].is_number() || !d[1].is_number()) {
      return f.Bad("formation.offsets", "each offset must be [forward, left] in metres");
    }
    run->offsets.push_back({d[0].get<double>(), d[1].get<double>()});
  }
  run->formation = true;
  run->formation_tol_m = fj.at("tol").get<double>();
  return core::Ok{};
}

core::Status ReadSummaryFields(const fs::path& path, RunFolderData* run) {
  const Fields f{run->summary, path.string()};
  for (const char* key : {"world", "engine", "law"}) {
    if (auto s = f.Text(key); !s) return s.error();
  }
  auto n = f.Number("n_robots");
  if (!n) return n.error();
  if (*n < 1 || *n != std::floor(*n) || *n > 1e7) {
    return f.Bad("n_robots", "must be a positive whole number");
  }
  run->n_robots = static_cast<int>(*n);
  auto tau_max = f.Number("tau_max");
  if (!tau_max) return tau_max.error();
  if (!(*tau_max > 0)) return f.Bad("tau_max", "must be positive");
  run->tau_max_Nm = *tau_max;
  for (const char* key : {"dt", "E0", "tol"}) {
    if (auto s = f.Number(key); !s) return s.error();
  }
  if (auto s = ReadGraph(f, run); !s) return s;
  if (auto s = ReadReference(f, run); !s) return s;
  return ReadFormation(f, run);
}

core::Status ReadRobot(const fs::path& summary_path, RunFolderData* run) {
  const Fields f{run->summary, summary_path.string()};
  auto robot_file = f.Text("robot_file");
  if (!robot_file) return robot_file.error();
  const json& wj = run->summary.contains("wheel_joints") ? run->summary.at("wheel_joints") : json();
  if (!wj.is_array() || wj.size() != 2 || !wj[0].is_string() || !wj[1].is_string()) {
    return f.Bad("wheel_joints", "must be the two wheel joints' names [left, right]");
  }
  const fs::path urdf = run->dir / *robot_file;
  auto robot = io::ReadUrdfFile(urdf.string(), urdf.string(), wj[0].get<std::string>(),
                                wj[1].get<std::string>());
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
core::Status CheckLength(const fs::path& summary_path, const RunFolderData& run) {
  const json& s = run.summary;
  const bool stopped = s.contains("anomaly") && s.at("anomaly").is_object();
  if (stopped || !s.contains("ticks") || !s.at("ticks").is_number()) return core::Ok{};
  const double t_end = s.at("ticks").get<double>() * s.at("dt").get<double>();
  const double t_last = run.t(run.ticks - 1);
  if (std::abs(t_last - t_end) <= 1e-9 * std::max(1.0, t_end)) return core::Ok{};
  return core::BadInput(run.trace.file(), run.trace.line_of_row(run.trace.rows() - 1), "",
                        "the trace ends at t = " + std::to_string(t_last) + " s but " +
                            summary_path.filename().string() + " says the run lasted " +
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
  const fs::path summary_path = dir / "summary.json";
  auto summary = ReadJsonObject(summary_path, "the run summary");
  if (!summary) return summary.error();
  run.summary = std::move(*summary);
  if (auto s = ReadSummaryFields(summary_path, &run); !s) return s.error();
  if (auto s = ReadRobot(summary_path, &run); !s) return s.error();
  auto trace = io::ReadTrace(dir / "trace.csv");
  if (!trace) return trace.error();
  run.trace = std::move(*trace);
  if (auto s = CheckTicks(&run); !s) return s.error();
  if (auto s = CheckLength(summary_path, run); !s) return s.error();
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

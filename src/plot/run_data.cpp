#include "plot/run_data.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/trace_reader.h"

namespace tocsim::plot {
namespace {

using nlohmann::json;

// a number field of summary.json; "inf" strings are how the writer spells infinity
core::Result<double> Number(const json& j, const std::string& key, const std::string& file) {
  if (!j.contains(key)) return core::BadInput(file, 0, key, "missing from the summary");
  const json& v = j.at(key);
  if (v.is_number()) return v.get<double>();
  if (v.is_string() && v.get<std::string>() == "inf") return HUGE_VAL;
  return core::BadInput(file, 0, key, "must be a number");
}

core::Result<std::string> Text(const json& j, const std::string& key, const std::string& file) {
  if (!j.contains(key) || !j.at(key).is_string()) {
    return core::BadInput(file, 0, key, "missing from the summary or not a string");
  }
  return j.at(key).get<std::string>();
}

core::Status ReadSummary(const std::filesystem::path& path, RunData* run) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::BadInput(file, 0, "", "cannot open the run summary for reading");
  std::ostringstream text;
  text << in.rdbuf();
  const json j = json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    return core::BadInput(file, 0, "", "not a JSON object (a summary.json from `tocsim run`)");
  }
  auto world = Text(j, "world", file);
  auto law = Text(j, "law", file);
  auto engine = Text(j, "engine", file);
  auto n = Number(j, "n_robots", file);
  auto tau_max = Number(j, "tau_max", file);
  auto e0 = Number(j, "E0", file);
  auto tol = Number(j, "tol", file);
  // null under a formation: T* does not apply (ALGORITHM.md section 9)
  const bool no_bound = j.contains("lower_bound") && j.at("lower_bound").is_null();
  auto lower = no_bound ? core::Result<double>(0.0) : Number(j, "lower_bound", file);
  for (const core::Diagnostic* d :
       {world.ok() ? nullptr : &world.error(), law.ok() ? nullptr : &law.error(),
        engine.ok() ? nullptr : &engine.error(), n.ok() ? nullptr : &n.error(),
        tau_max.ok() ? nullptr : &tau_max.error(), e0.ok() ? nullptr : &e0.error(),
        tol.ok() ? nullptr : &tol.error(), lower.ok() ? nullptr : &lower.error()}) {
    if (d) return *d;
  }
  if (*n < 1 || *n != std::floor(*n) || *n > 1e7) {
    return core::BadInput(file, 0, "n_robots", "must be a positive whole number");
  }
  run->world = *world;
  run->law = *law;
  run->engine = *engine;
  run->n_robots = static_cast<int>(*n);
  run->tau_max_Nm = *tau_max;
  run->E0 = *e0;
  run->tol = *tol;
  run->lower_bound_s = *lower;
  if (j.contains("formation") && j.at("formation").is_object()) {
    const json& f = j.at("formation");
    auto tol_f = Number(f, "tol", file);
    if (!tol_f) return tol_f.error();
    FormationSummary fs;
    fs.tol_m = *tol_f;
    if (f.contains("settle_time") && f.at("settle_time").is_number()) {
      fs.settle_time = f.at("settle_time").get<double>();
    }
    if (f.contains("shape") && f.at("shape").is_string()) fs.shape = f.at("shape");
    run->formation = fs;
  }
  if (j.contains("convergence_time") && j.at("convergence_time").is_number()) {
    run->convergence_time_s = j.at("convergence_time").get<double>();
  }
  const json* q = j.contains("reference_wheel_speeds") ? &j.at("reference_wheel_speeds") : nullptr;
  if (!q || !q->is_array() || q->size() != 2 || !(*q)[0].is_number() || !(*q)[1].is_number()) {
    return core::BadInput(file, 0, "reference_wheel_speeds",
                          "must be a list of two numbers (right, left wheel, rad/s)");
  }
  run->q_r = {(*q)[0].get<double>(), (*q)[1].get<double>()};
  if (j.contains("reference_schedule") && j.at("reference_schedule").is_array()) {
    for (const json& seg : j.at("reference_schedule")) {
      if (!seg.is_object() || !seg.contains("t") || !seg.contains("wR") || !seg.contains("wL") ||
          !seg.at("t").is_number() || !seg.at("wR").is_number() || !seg.at("wL").is_number()) {
        return core::BadInput(file, 0, "reference_schedule", "each entry needs numbers t, wR, wL");
      }
      run->schedule.push_back(
          {seg.at("t").get<double>(), seg.at("wR").get<double>(), seg.at("wL").get<double>()});
    }
  }
  return core::Ok{};
}

}  // namespace

core::Result<RunData> LoadRun(const std::filesystem::path& dir) {
  RunData run;
  run.dir = dir;
  if (auto s = ReadSummary(dir / "summary.json", &run); !s) return s.error();
  auto table = io::ReadTrace(dir / "trace.csv");
  if (!table) return table.error();
  const io::CsvTable& tr = *table;
  run.has_slip = tr.has("slipR") && tr.has("slipL");
  run.robots.resize(static_cast<std::size_t>(run.n_robots));

  const auto& t = tr.column("t");
  const auto& robot = tr.column("robot");
  const auto& wR = tr.column("wR");
  const auto& wL = tr.column("wL");
  const auto& aR = tr.column("aR");
  const auto& aL = tr.column("aL");
  const auto& tauR = tr.column("tauR");
  const auto& tauL = tr.column("tauL");
  const auto& x = tr.column("x");
  const auto& y = tr.column("y");
  static const std::vector<double> kNone;
  const auto& slipR = run.has_slip ? tr.column("slipR") : kNone;
  const auto& slipL = run.has_slip ? tr.column("slipL") : kNone;
  // a formation run: slots, and each robot's own wheel-speed reference for E(t)
  const bool formation = run.formation.has_value();
  if (formation) {
    for (const char* c : {"sx", "sy", "wR_ref", "wL_ref"}) {
      if (!tr.has(c)) {
        return core::BadInput(tr.file(), 1, c,
                              "missing: the summary has a formation, so the trace needs the "
                              "formation columns sx, sy, syaw, wR_ref, wL_ref");
      }
    }
  }
  const auto& sx = formation ? tr.column("sx") : kNone;
  const auto& sy = formation ? tr.column("sy") : kNone;
  const auto& wR_ref = formation ? tr.column("wR_ref") : kNone;
  const auto& wL_ref = formation ? tr.column("wL_ref") : kNone;

  // rows of one logged tick are consecutive: robots 0..N-1 at the same t
  std::size_t row = 0;
  while (row < tr.rows()) {
    const double tick_t = t[row];
    double e = 0, f = 0;
    int count = 0;
    for (; row < tr.rows() && t[row] == tick_t; ++row, ++count) {
      const double id = robot[row];
      if (id < 0 || id >= run.n_robots || id != std::floor(id)) {
        return core::BadInput(tr.file(), tr.line_of_row(row), "column robot",
                              "robot id must be a whole number in 0.." +
                                  std::to_string(run.n_robots - 1) + " (summary.json has " +
                                  std::to_string(run.n_robots) + " robots)");
      }
      RobotSeries& s = run.robots[static_cast<std::size_t>(id)];
      s.t_s.push_back(tick_t);
      s.wR.push_back(wR[row]);
      s.wL.push_back(wL[row]);
      s.aR.push_back(aR[row]);
      s.aL.push_back(aL[row]);
      s.tauR.push_back(tauR[row]);
      s.tauL.push_back(tauL[row]);
      if (run.has_slip) {
        s.slipR.push_back(slipR[row]);
        s.slipL.push_back(slipL[row]);
      }
      s.x.push_back(x[row]);
      s.y.push_back(y[row]);
      std::array<double, 2> q_r = run.ReferenceAt(tick_t);
      if (formation) {
        s.sx.push_back(sx[row]);
        s.sy.push_back(sy[row]);
        q_r = {wR_ref[row], wL_ref[row]};
        f = std::max(f, std::hypot(x[row] - sx[row], y[row] - sy[row]));
      }
      e = std::max({e, std::abs(wR[row] - q_r[0]), std::abs(wL[row] - q_r[1])});
    }
    if (count != run.n_robots) {
      return core::BadInput(tr.file(), tr.line_of_row(row - 1), "",
                            "the tick at t = " + std::to_string(tick_t) + " s has " +
                                std::to_string(count) + " rows, the run has " +
                                std::to_string(run.n_robots) + " robots");
    }
    run.error_t_s.push_back(tick_t);
    run.error.push_back(e);
    if (formation) run.formation_error.push_back(f);
  }
  if (run.error.empty()) return core::BadInput(tr.file(), 0, "", "the trace has no rows");
  return run;
}

void TrimToTime(RunData* run, double t_max_s) {
  const auto keep = [&](const std::vector<double>& t) {
    std::size_t k = 0;
    while (k < t.size() && t[k] <= t_max_s) ++k;
    return std::min(t.size(), std::max<std::size_t>(k, 2));
  };
  for (RobotSeries& r : run->robots) {
    const std::size_t k = keep(r.t_s);
    for (std::vector<double>* v : {&r.t_s, &r.wR, &r.wL, &r.aR, &r.aL, &r.tauR, &r.tauL, &r.slipR,
                                   &r.slipL, &r.x, &r.y, &r.sx, &r.sy}) {
      if (v->size() > k) v->resize(k);
    }
  }
  const std::size_t k = keep(run->error_t_s);
  run->error_t_s.resize(k);
  run->error.resize(std::min(run->error.size(), k));
  run->formation_error.resize(std::min(run->formation_error.size(), k));
}

std::array<double, 2> RunData::ReferenceAt(double t_s) const {
  std::array<double, 2> q = q_r;
  for (const auto& seg : schedule) {
    if (seg[0] <= t_s) q = {seg[1], seg[2]};
  }
  return q;
}

}  // namespace tocsim::plot

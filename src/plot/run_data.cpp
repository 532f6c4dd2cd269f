#include "plot/run_data.h"

#include <algorithm>
#include <cmath>

#include "io/run_folder.h"
#include "io/trace_reader.h"

namespace tocsim::plot {
namespace {

// the summary's fields a plot needs (io/run_folder.h declares them all)
core::Status ReadSummary(const io::Summary& j, RunData* run) {
  const std::string& file = j.file();
  auto world = j.RequireText("world");
  auto law = j.RequireText("law");
  auto engine = j.RequireText("engine");
  auto n = j.RequireNumber("n_robots");
  auto tau_max = j.RequireNumber("tau_max");
  auto e0 = j.RequireNumber("E0");
  auto tol = j.RequireNumber("tol");
  for (const core::Diagnostic* d :
       {world.ok() ? nullptr : &world.error(), law.ok() ? nullptr : &law.error(),
        engine.ok() ? nullptr : &engine.error(), n.ok() ? nullptr : &n.error(),
        tau_max.ok() ? nullptr : &tau_max.error(), e0.ok() ? nullptr : &e0.error(),
        tol.ok() ? nullptr : &tol.error()}) {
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
  // null under a formation: T* does not apply (ALGORITHM.md section 9)
  if (!j.Has("formation.tol")) {
    auto lower = j.RequireNumber("lower_bound");
    if (!lower) return lower.error();
    run->lower_bound_s = *lower;
  }
  if (j.Has("formation.tol")) {
    FormationSummary fs;
    fs.tol_m = *j.Number("formation.tol");
    fs.settle_time = j.Number("formation.settle_time");
    if (auto shape = j.Text("formation.shape")) fs.shape = *shape;
    run->formation = fs;
  }
  run->convergence_time_s = j.Number("convergence_time");
  auto q = j.Numbers("reference_wheel_speeds");
  if (!q || q->size() != 2) {
    return core::BadInput(file, 0, "reference_wheel_speeds",
                          "must be a list of two numbers (right, left wheel, rad/s)");
  }
  run->q_r = {(*q)[0], (*q)[1]};
  if (j.Has("wheel_radius_scale")) {
    auto scale = j.Numbers("wheel_radius_scale");
    if (!scale || scale->size() != static_cast<std::size_t>(run->n_robots)) {
      return core::BadInput(file, 0, "wheel_radius_scale",
                            "must be a list of one number per robot");
    }
    run->speed_scale = *scale;
  }
  auto schedule = j.Rows("reference_schedule", {"t", "wR", "wL"});
  if (!schedule) return schedule.error();
  for (const std::vector<double>& seg : *schedule)
    run->schedule.push_back({seg[0], seg[1], seg[2]});
  return core::Ok{};
}

}  // namespace

core::Result<RunData> LoadRun(const std::filesystem::path& dir) {
  RunData run;
  run.dir = dir;
  auto summary = io::Summary::Read(dir);
  if (!summary) return summary.error();
  if (auto s = ReadSummary(*summary, &run); !s) return s.error();
  auto table = io::ReadTrace(io::TraceIn(dir));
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
      // the robot's own reference; E on the normalised speeds when the wheels differ
      const double rho =
          run.speed_scale.empty() ? 1.0 : run.speed_scale[static_cast<std::size_t>(id)];
      std::array<double, 2> q_r = run.ReferenceAt(tick_t);
      q_r = {q_r[0] / rho, q_r[1] / rho};
      if (formation) {
        s.sx.push_back(sx[row]);
        s.sy.push_back(sy[row]);
        q_r = {wR_ref[row], wL_ref[row]};
        f = std::max(f, std::hypot(x[row] - sx[row], y[row] - sy[row]));
      }
      e = std::max({e, rho * std::abs(wR[row] - q_r[0]), rho * std::abs(wL[row] - q_r[1])});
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

#include "io/trace_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "model/trace_column.h"

namespace tocsim::io {

std::string TraceHeader(bool with_slip, bool with_formation) {
  std::string h;
  for (const model::TraceColumnInfo& c : model::kTraceColumns) {
    if (!model::InTrace(c, with_slip, with_formation)) continue;
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h + "\n";
}

namespace {

// room for any number to_chars writes ("-2.2250738585072014e-308" is 24) or a robot index, and
// the comma after it
constexpr std::size_t kNumberRoom = 32;
constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// the shortest decimal that reads back as `value`, at `p`; returns the end
char* WriteNumber(char* p, double value) {
  // to_chars would write a NaN with its sign bit as "-nan"; the trace has one word for NaN
  if (std::isnan(value)) return std::copy_n("nan", 3, p);
  // infinities come out as "inf" and "-inf"
  return std::to_chars(p, p + kNumberRoom, value).ptr;
}

}  // namespace

void AppendNumber(std::string* out, double value) {
  char buf[kNumberRoom];
  out->append(buf, WriteNumber(buf, value));
}

TraceWriter::TraceWriter(const std::filesystem::path& path, int log_every, std::int64_t last_tick,
                         bool with_slip, bool with_formation)
    : file_(path), log_every_(log_every), last_tick_(last_tick) {
  file_.Write(TraceHeader(with_slip, with_formation));
  for (const model::TraceColumnInfo& c : model::kTraceColumns) {
    if (model::InTrace(c, with_slip, with_formation)) columns_.push_back(&c);
  }
  buffer_.resize(kChunkBytes + kNumberRoom * model::kTraceColumns.size());
}

void TraceWriter::Flush() {
  file_.Write(std::string_view(buffer_.data(), used_));
  used_ = 0;
}

void TraceWriter::OnTick(const model::TickView& view) {
  if (view.k % log_every_ != 0 && view.k != last_tick_) return;
  // the time is the same on every row of the tick: formatted once
  char t_text[kNumberRoom];
  const std::size_t t_size = static_cast<std::size_t>(WriteNumber(t_text, view.t_s) - t_text);
  for (std::size_t i = 0; i < view.robots.size(); ++i) {
    if (used_ > kChunkBytes) Flush();
    // the columns of model::kTraceColumns in place, each followed by a comma; the robot index as
    // an integer; the last comma becomes the end of the line
    char* p = buffer_.data() + used_;
    for (const model::TraceColumnInfo* column : columns_) {
      const model::TraceColumnInfo& col = *column;
      if (col.column == model::TraceColumn::kT) {
        p = std::copy_n(t_text, t_size, p);
      } else if (col.column == model::TraceColumn::kRobot) {
        p = std::to_chars(p, p + kNumberRoom, i).ptr;
      } else {
        p = WriteNumber(p, col.get(view, i));
      }
      *p++ = ',';
    }
    p[-1] = '\n';
    used_ = static_cast<std::size_t>(p - buffer_.data());
  }
  if (view.k == last_tick_) Flush();
}

namespace {

nlohmann::json OptionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// JSON has no infinity: an unbounded alpha_max is written as the string "inf"
nlohmann::json Number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return nullptr;
  return v;
}

// the rigid-body engine's report (issue 10); wall times stay out, so the file is reproducible
// why the run stopped (null for a run that ran its whole duration)
nlohmann::ordered_json AnomalyJson(const std::optional<model::Anomaly>& stop) {
  if (!stop) return nullptr;
  const model::Anomaly& a = *stop;
  return {{"kind", model::AnomalyName(a.kind)},
          {"robot", a.robot >= 0 ? nlohmann::ordered_json(a.robot) : nlohmann::ordered_json()},
          {"t", a.t_s},
          {"tick", a.tick},
          {"pitch_deg", Number(a.pitch_deg)},
          {"roll_deg", Number(a.roll_deg)},
          {"z_m", Number(a.z_m)},
          {"detail", a.detail}};
}

void AddRigidReport(const model::RigidReport& r, const std::optional<model::Anomaly>& stop,
                    nlohmann::ordered_json* j) {
  const model::EnergyAudit& e = r.energy;
  (*j)["energy"] = {
      {"motor_work_J", e.motor_work_J},         {"integrator_J", e.integrator_J},
      {"kinetic_change_J", e.kinetic_change_J}, {"potential_change_J", e.potential_change_J},
      {"dissipated_J", e.dissipated_J},         {"created_max_J", e.created_max_J},
      {"created_max_t", e.created_max_t_s},     {"created_ticks", e.created_ticks},
      {"refined_ticks", e.refined_ticks}};
  (*j)["anomaly"] = AnomalyJson(stop);
  nlohmann::json fraction = nlohmann::json::array(), slip_torque = nlohmann::json::array();
  nlohmann::json traction = nlohmann::json::array();
  for (const model::Support& s : r.support) {
    fraction.push_back(s.wheel_load_fraction);
    slip_torque.push_back(s.slip_torque_Nm);
    traction.push_back(Number(s.traction_time_s));
  }
  (*j)["support"] = {{"wheel_load_fraction", std::move(fraction)},
                     {"slip_torque_Nm", std::move(slip_torque)},
                     {"traction_time", std::move(traction)},
                     {"traction_bound", Number(r.traction_bound_s)}};
  const model::RobotContacts& c = r.contacts;
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& [a, b] : c.pairs) pairs.push_back({a, b});
  (*j)["robot_contacts"] = {{"count", c.count},
                            {"first_t", OptionalNumber(c.first_t_s)},
                            {"max_impulse_Ns", c.max_impulse_Ns},
                            {"max_force_N", c.max_force_N},
                            {"pairs", std::move(pairs)}};
  (*j)["warnings"] = r.warnings;
}

// which run it is: the first keys of summary.json and profile.json
nlohmann::ordered_json RunIdentity(const model::RunSummary& s) {
  nlohmann::ordered_json j;
  j["world"] = s.world;
  j["engine"] = s.engine;
  j["law"] = s.law;
  j["n_robots"] = s.n_robots;
  return j;
}

// the formation block: what was asked, as resolved, and F(t)'s summary (ALGORITHM.md section 9)
nlohmann::ordered_json FormationJson(const model::FormationReport& f,
                                     const model::FormationSpec& spec) {
  nlohmann::ordered_json j;
  j["settle_time"] = OptionalNumber(f.settle_time_s);
  j["final_error_m"] = f.final_error_m;
  j["rms_error_last_s_m"] = f.rms_error_last_s_m;
  j["max_error_m"] = f.max_error_m;
  j["heading_error_max_rad"] = f.heading_error_max_rad;
  j["tol"] = f.tol_m;
  j["shape"] = spec.shape_kind;
  j["bandwidth"] = f.bandwidth_radps;
  j["v_bound"] = f.v_bound_mps;
  j["w_bound"] = f.w_bound_radps;
  nlohmann::json offsets = nlohmann::json::array();
  for (const Eigen::Vector2d& d : spec.offsets) offsets.push_back({d[0], d[1]});
  j["offsets"] = std::move(offsets);
  j["origin"] = {spec.origin.x_m, spec.origin.y_m, spec.origin.yaw_rad};
  return j;
}

}  // namespace

std::string SummaryJson(const model::RunSummary& s, const model::World& world) {
  nlohmann::ordered_json j = RunIdentity(s);
  j["dt"] = s.dt_s;
  j["duration"] = s.duration_s;
  j["ticks"] = s.ticks;
  j["tau_max"] = s.tau_max_Nm;
  j["params"] = {{"m", s.m},   {"J", s.J},   {"r", s.r},   {"b", s.b},
                 {"c1", s.c1}, {"c2", s.c2}, {"Iw", s.Iw}, {"wheel_inertia", s.wheel_inertia}};
  j["gain"] = Number(s.gain);
  j["alpha_max"] = Number(s.alpha_max);
  j["E0"] = s.E0;
  j["tol"] = world.spec.tol;
  j["convergence_time"] = OptionalNumber(s.convergence_time_s);
  j["landing_time"] = OptionalNumber(s.landing_time_s);
  // a formation's targets move: T* (a bound for a fixed target) does not apply
  const bool formation = s.formation.has_value();
  j["lower_bound"] = formation ? nlohmann::json(nullptr) : nlohmann::json(s.lower_bound_s);
  j["optimality_ratio"] = OptionalNumber(s.optimality_ratio);
  j["saturated_fraction"] = OptionalNumber(s.saturated_fraction);
  j["max_abs_torque"] = s.max_abs_torque_Nm;
  j["final_error"] = s.final_error;
  j["overshoot"] = s.overshoot_rel;
  j["max_crossings"] = s.max_crossings;
  j["max_hops"] = s.max_hops;
  j["relay_bound"] = formation ? nlohmann::json(nullptr) : nlohmann::json(s.relay_bound_s);
  j["reversals"] = s.reversals;
  j["steady_state"] = {{"from_t", s.steady.from_t_s},
                       {"speed_error_max_rel", s.steady.speed_error_max_rel},
                       {"speed_error_rms_rel", s.steady.speed_error_rms_rel},
                       {"accel_error_max_rel", s.steady.accel_error_max_rel},
                       {"accel_error_rms_rel", s.steady.accel_error_rms_rel},
                       {"torque_saturated_fraction", s.steady.torque_saturated_fraction}};
  j["noise"] = {{"seed", world.spec.noise.seed},
                {"speed_std", world.spec.noise.speed_std_radps},
                {"torque_std", world.spec.noise.torque_std_Nm}};
  if (world.spec.noise.pose_std_m > 0.0 || world.spec.noise.pose_std_rad > 0.0) {
    j["noise"]["pose_std"] = {world.spec.noise.pose_std_m, world.spec.noise.pose_std_rad};
  }
  if (s.formation) j["formation"] = FormationJson(*s.formation, world.spec.formation);
  if (s.has_slip) j["slip"] = {{"max", s.slip_max_mps}, {"rms", s.slip_rms_mps}};
  if (s.rigid) {
    AddRigidReport(*s.rigid, s.stop, &j);
  } else {
    j["anomaly"] = AnomalyJson(s.stop);
  }
  const Eigen::Vector2d q_r = world.ReferenceWheelSpeeds(0.0);
  j["reference_wheel_speeds"] = {q_r[0], q_r[1]};
  // the whole piecewise-constant schedule, so tools can compute E(t) after each step
  nlohmann::json schedule = nlohmann::json::array();
  for (const model::ReferenceSegment& seg : world.spec.reference) {
    const Eigen::Vector2d q = world.params.WheelSpeeds(seg.v_mps, seg.omega_radps);
    schedule.push_back({{"t", seg.t_s}, {"wR", q[0]}, {"wL", q[1]}});
  }
  j["reference_schedule"] = std::move(schedule);
  nlohmann::ordered_json graph;
  graph["topology"] = world.spec.topology;
  graph["directed"] = world.spec.directed;
  graph["pinned"] = world.graph.pinned_list();
  graph["edge_count"] = world.graph.edge_count();
  if (world.graph.edge_count() <= 200000) {
    nlohmann::json edges = nlohmann::json::array();
    for (const auto& [a, b] : world.graph.edges()) edges.push_back({a, b});
    graph["edges"] = std::move(edges);
  }
  j["graph"] = std::move(graph);
  j["robot_file"] = "robot.urdf";
  j["wheel_joints"] = {world.robot.joints[world.robot.left_wheel_joint].name,
                       world.robot.joints[world.robot.right_wheel_joint].name};
  return j.dump(2) + "\n";
}

std::string ProfileJson(const model::RunSummary& s) {
  nlohmann::ordered_json j = RunIdentity(s);
  j["ticks"] = s.ticks;
  j["wall_time_s"] = s.wall_time_s;
  nlohmann::ordered_json phases = nlohmann::ordered_json::array();
  for (const model::PhaseTime& p : model::ProfileRows(s.profile, s.wall_time_s)) {
    const double share = s.wall_time_s > 0.0 ? p.seconds / s.wall_time_s : 0.0;
    phases.push_back({{"phase", p.name}, {"seconds", p.seconds}, {"share", share}});
  }
  j["phases"] = std::move(phases);
  return j.dump(2) + "\n";
}

core::Result<std::string> RunFolderWorldYaml(const model::World& world) {
  std::string text;
  try {
    YAML::Node root = YAML::Load(world.spec.source_text);
    root["robot"] = "robot.urdf";
    // the run's name, which would otherwise become the stem of the copy ("world")
    if (!root["name"]) root["name"] = world.spec.name;
    // a plugin named by a relative path is kept by the path it was found at
    if (!world.spec.controller.plugin_path.empty() && root["controller"] &&
        root["controller"]["plugin"]) {
      const std::filesystem::path plugin(world.spec.controller.plugin_path);
      root["controller"]["plugin"] =
          plugin.is_absolute() || plugin.string().find('/') == std::string::npos
              ? plugin.string()
              : std::filesystem::absolute(plugin).lexically_normal().string();
    }
    YAML::Emitter out;
    out << root;
    text = std::string(out.c_str()) + "\n";
  } catch (const YAML::Exception& e) {
    return core::Internal("cannot copy the world " + world.spec.file + ": " + e.what());
  }
  return text;
}

core::Status WriteRunFolder(const std::filesystem::path& dir, const model::RunSummary& summary,
                            const model::World& world) {
  const auto copy = [](const std::string& from, const std::filesystem::path& to) -> core::Status {
    std::ifstream in(from, std::ios::binary);
    if (!in) return core::Internal("cannot read " + from + " to copy it into the run folder");
    std::ostringstream text;
    text << in.rdbuf();
    return core::WriteFileAtomically(to, text.str());
  };
  if (auto s = copy(world.robot_urdf_path(), dir / "robot.urdf"); !s) return s;
  // the world, pointing at the copied robot, so `tocsim run DIR/world.yaml` reproduces the run
  {
    auto text = RunFolderWorldYaml(world);
    if (!text) return text.error();
    if (auto s = core::WriteFileAtomically(dir / "world.yaml", *text); !s) return s;
  }
  return core::WriteFileAtomically(dir / "summary.json", SummaryJson(summary, world));
}

}  // namespace tocsim::io

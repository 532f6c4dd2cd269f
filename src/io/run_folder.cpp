#include "io/run_folder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/atomic_file.h"
#include "core/check.h"

namespace tocsim::io {

const std::vector<std::string>& RunOwnedFiles() {
  static const std::vector<std::string> kOwned = {
      std::string(kTraceFile), std::string(kTraceH5File), std::string(kSummaryFile),
      std::string(kRobotFile), std::string(kWorldFile),   std::string(kProfileFile),
      std::string(kMeshDir)};
  return kOwned;
}

std::filesystem::path TraceIn(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(In(dir, kTraceFile), ec)) return In(dir, kTraceFile);
  if (std::filesystem::is_regular_file(In(dir, kTraceH5File), ec)) return In(dir, kTraceH5File);
  return In(dir, kTraceFile);
}

bool HasTrace(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(TraceIn(dir), ec);
}

namespace {

using Json = nlohmann::ordered_json;

/// What a row of the field table writes from.
struct Source {
  const model::RunSummary& s;
  const model::World& world;
};

/// A field's value for this run, or nullopt when the field does not apply (it is left out).
using Writer = std::optional<Json> (*)(const Source&);

/// A row of the field table: the field as documented, and how it is written. A row without a
/// writer documents a part of an object another row writes whole (the anomaly's fields).
struct Row {
  SummaryField field;
  Writer write;
};

Json OptionalNumber(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

// JSON has no infinity: an unbounded alpha_max is written as the string "inf"
Json Number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return nullptr;
  return v;
}

// why the run stopped (null for a run that ran its whole duration)
Json AnomalyJson(const std::optional<model::Anomaly>& stop) {
  if (!stop) return nullptr;
  const model::Anomaly& a = *stop;
  return {{"kind", model::AnomalyName(a.kind)},
          {"robot", a.robot >= 0 ? Json(a.robot) : Json()},
          {"t", a.t_s},
          {"tick", a.tick},
          {"pitch_deg", Number(a.pitch_deg)},
          {"roll_deg", Number(a.roll_deg)},
          {"z_m", Number(a.z_m)},
          {"detail", a.detail}};
}

// a formation's targets move: the bounds for a fixed target (T*, T_d) do not apply
Json UnlessFormation(const Source& c, double v) { return c.s.formation ? Json(nullptr) : Json(v); }

const model::FormationReport* FormationOf(const Source& c) {
  return c.s.formation ? &*c.s.formation : nullptr;
}

const model::RigidReport* RigidOf(const Source& c) { return c.s.rigid ? &*c.s.rigid : nullptr; }

// the rows below read best as one table; the macros keep each row on a line or two
#define TOCSIM_ALL(expr) \
  []([[maybe_unused]] const Source& c) -> std::optional<Json> { return Json(expr); }
#define TOCSIM_IF(cond, expr)                                       \
  []([[maybe_unused]] const Source& c) -> std::optional<Json> {     \
    return (cond) ? std::optional<Json>(Json(expr)) : std::nullopt; \
  }
#define TOCSIM_FORMATION(expr)                                  \
  []([[maybe_unused]] const Source& c) -> std::optional<Json> { \
    const model::FormationReport* f = FormationOf(c);           \
    return f ? std::optional<Json>(Json(expr)) : std::nullopt;  \
  }
#define TOCSIM_RIGID(expr)                                      \
  []([[maybe_unused]] const Source& c) -> std::optional<Json> { \
    const model::RigidReport* r = RigidOf(c);                   \
    return r ? std::optional<Json>(Json(expr)) : std::nullopt;  \
  }

Json SupportList(const model::RigidReport& r, double model::Support::*field) {
  Json list = Json::array();
  for (const model::Support& s : r.support) list.push_back(Number(s.*field));
  return list;
}

Json ContactPairs(const model::RobotContacts& c) {
  Json pairs = Json::array();
  for (const auto& [a, b] : c.pairs) pairs.push_back({a, b});
  return pairs;
}

Json WarningList(const std::vector<model::Warning>& warnings) {
  Json list = Json::array();
  for (const model::Warning& w : warnings)
    list.push_back({{"kind", w.kind}, {"message", w.message}});
  return list;
}

Json Offsets(const model::FormationSpec& spec) {
  Json offsets = Json::array();
  for (const Eigen::Vector2d& d : spec.offsets) offsets.push_back({d[0], d[1]});
  return offsets;
}

Json ReferenceWheelSpeeds(const model::World& world) {
  const Eigen::Vector2d q_r = world.ReferenceWheelSpeeds(0.0);
  return {q_r[0], q_r[1]};
}

// the whole piecewise-constant schedule, so tools can compute E(t) after each step (each entry's
// keys in JSON's sorted order: t, wL, wR, as the file has always had them)
Json Schedule(const model::World& world) {
  nlohmann::json schedule = nlohmann::json::array();
  for (const model::ReferenceSegment& seg : world.spec.reference) {
    const Eigen::Vector2d q = world.params.WheelSpeeds(seg.v_mps, seg.omega_radps);
    schedule.push_back({{"t", seg.t_s}, {"wR", q[0]}, {"wL", q[1]}});
  }
  return schedule;
}

// the edge list only up to 200,000 edges: a complete graph of 1,000 robots would be 20 MB of JSON
constexpr std::int64_t kMaxListedEdges = 200000;

Json Edges(const model::Graph& g) {
  Json edges = Json::array();
  for (const auto& [a, b] : g.edges()) edges.push_back({a, b});
  return edges;
}

Json WheelJoints(const model::World& w) {
  return {w.robot.joints[w.robot.left_wheel_joint].name,
          w.robot.joints[w.robot.right_wheel_joint].name};
}

bool LimitsDiffer(const model::World& w) {
  for (int i = 0; i < static_cast<int>(w.robot_tau_max_Nm.size()); ++i) {
    if (w.TauMaxOf(i) != w.spec.tau_max_Nm) return true;
  }
  return false;
}

Json RobotTauMax(const model::World& w) {
  Json out = Json::array();
  for (int i = 0; i < w.n_robots(); ++i) out.push_back(w.TauMaxOf(i));
  return out;
}

Json SpeedScales(const model::World& w) {
  Json out = Json::array();
  for (int i = 0; i < w.n_robots(); ++i) out.push_back(w.SpeedScaleOf(i));
  return out;
}

bool HasPoseNoise(const Source& c) {
  return c.world.spec.noise.pose_std_m > 0.0 || c.world.spec.noise.pose_std_rad > 0.0;
}

// clang-format off
const std::vector<Row>& Table() {
  static const std::vector<Row> kRows = {
    {{"world", "string", "", "all", "the world's name"}, TOCSIM_ALL(c.s.world)},
    {{"engine", "string", "", "all", "ideal or bullet"}, TOCSIM_ALL(c.s.engine)},
    {{"law", "string", "", "all", "the control law (or the plugin's name)"}, TOCSIM_ALL(c.s.law)},
    {{"n_robots", "integer", "", "all", "robots in the team"}, TOCSIM_ALL(c.s.n_robots)},
    {{"dt", "number", "s", "all", "the control period"}, TOCSIM_ALL(c.s.dt_s)},
    {{"duration", "number", "s", "all", "simulated time asked for"}, TOCSIM_ALL(c.s.duration_s)},
    {{"ticks", "integer", "", "all", "control ticks run (fewer when the run stopped)"}, TOCSIM_ALL(c.s.ticks)},
    {{"tau_max", "number", "N m", "all", "the torque limit every torque is clamped to"}, TOCSIM_ALL(c.s.tau_max_Nm)},
    {{"params.m", "number", "kg", "all", "robot mass (from the URDF)"}, TOCSIM_ALL(c.s.m)},
    {{"params.J", "number", "kg m^2", "all", "robot yaw inertia about its centre of mass"}, TOCSIM_ALL(c.s.J)},
    {{"params.r", "number", "m", "all", "wheel radius"}, TOCSIM_ALL(c.s.r)},
    {{"params.b", "number", "m", "all", "half the wheel separation"}, TOCSIM_ALL(c.s.b)},
    {{"params.c1", "number", "kg m^2", "all", "diagonal of the wheel-space inertia C (ALGORITHM.md section 1)"}, TOCSIM_ALL(c.s.c1)},
    {{"params.c2", "number", "kg m^2", "all", "off-diagonal of C"}, TOCSIM_ALL(c.s.c2)},
    {{"params.Iw", "number", "kg m^2", "all", "a wheel's spin inertia"}, TOCSIM_ALL(c.s.Iw)},
    {{"params.wheel_inertia", "boolean", "", "all", "the ideal model adds Iw to C (model.wheel_inertia)"}, TOCSIM_ALL(c.s.wheel_inertia)},
    {{"robot_tau_max", "list of numbers", "N m", "limits that differ", "each robot's own torque limit (README, \"Heterogeneous teams\")"}, TOCSIM_IF(LimitsDiffer(c.world), RobotTauMax(c.world))},
    {{"wheel_radius_scale", "list of numbers", "", "wheels that differ", "each robot's r_i / r: E compares its wheel speeds times it (README, \"Heterogeneous teams\")"}, TOCSIM_IF(c.world.wheel_radii_differ(), SpeedScales(c.world))},
    {{"gain", "number", "1/s", "all", "the consensus gain k as resolved"}, TOCSIM_ALL(Number(c.s.gain))},
    {{"alpha_max", "number or \"inf\"", "", "all", "the cap on the time-optimal scale alpha"}, TOCSIM_ALL(Number(c.s.alpha_max))},
    {{"E0", "number", "rad/s", "all", "the initial error E(0) (ALGORITHM.md section 5)"}, TOCSIM_ALL(c.s.E0)},
    {{"tol", "number", "", "all", "the convergence band, a fraction of E0"}, TOCSIM_ALL(c.world.spec.tol)},
    {{"convergence_time", "number or null", "s", "all", "t_c: E <= tol E0 from here on; null when never, or when the run stopped"}, TOCSIM_ALL(OptionalNumber(c.s.convergence_time_s))},
    {{"landing_time", "number or null", "s", "all", "the first tick at which E <= 1e-9 E0"}, TOCSIM_ALL(OptionalNumber(c.s.landing_time_s))},
    {{"lower_bound", "number or null", "s", "all", "T*: no law reaches the reference sooner (null with a formation)"}, TOCSIM_ALL(UnlessFormation(c, c.s.lower_bound_s))},
    {{"optimality_ratio", "number or null", "", "all", "t_c / T*"}, TOCSIM_ALL(OptionalNumber(c.s.optimality_ratio))},
    {{"saturated_fraction", "number or null", "", "all", "share of ticks before t_c with some |tau| = tau_max"}, TOCSIM_ALL(OptionalNumber(c.s.saturated_fraction))},
    {{"max_abs_torque", "number", "N m", "all", "largest |tau| applied"}, TOCSIM_ALL(c.s.max_abs_torque_Nm)},
    {{"final_error", "number", "rad/s", "all", "E at the last tick"}, TOCSIM_ALL(c.s.final_error)},
    {{"overshoot", "number", "", "all", "largest excursion of a wheel's error past zero, over E0"}, TOCSIM_ALL(c.s.overshoot_rel)},
    {{"max_crossings", "integer", "", "all", "most swings of one wheel's error across the tol band"}, TOCSIM_ALL(c.s.max_crossings)},
    {{"max_hops", "integer", "", "all", "d_max: most hops from a pinned robot to any robot"}, TOCSIM_ALL(c.s.max_hops)},
    {{"relay_bound", "number or null", "s", "all", "T_d = max_i (d_i dt + T*_i): the information bound (ALGORITHM.md section 8; null with a formation)"}, TOCSIM_ALL(UnlessFormation(c, c.s.relay_bound_s))},
    {{"reversals", "integer", "", "all", "chatter: ticks after t_c on which a torque flips sign at >= tau_max / 2"}, TOCSIM_ALL(c.s.reversals)},
    {{"steady_state.from_t", "number", "s", "all", "start of the steady-state window (t_c, or the last second)"}, TOCSIM_ALL(c.s.steady.from_t_s)},
    {{"steady_state.speed_error_max_rel", "number", "", "all", "max of E(t) / E0 over the window"}, TOCSIM_ALL(c.s.steady.speed_error_max_rel)},
    {{"steady_state.speed_error_rms_rel", "number", "", "all", "RMS of E(t) / E0 over the window"}, TOCSIM_ALL(c.s.steady.speed_error_rms_rel)},
    {{"steady_state.accel_error_max_rel", "number", "", "all", "max wheel-acceleration error over the initial acceleration scale"}, TOCSIM_ALL(c.s.steady.accel_error_max_rel)},
    {{"steady_state.accel_error_rms_rel", "number", "", "all", "its RMS"}, TOCSIM_ALL(c.s.steady.accel_error_rms_rel)},
    {{"steady_state.torque_saturated_fraction", "number", "", "all", "share of window ticks with some |tau| = tau_max"}, TOCSIM_ALL(c.s.steady.torque_saturated_fraction)},
    {{"noise.seed", "integer", "", "all", "the noise seed"}, TOCSIM_ALL(c.world.spec.noise.seed)},
    {{"noise.speed_std", "number", "rad/s", "all", "wheel-speed measurement noise"}, TOCSIM_ALL(c.world.spec.noise.speed_std_radps)},
    {{"noise.torque_std", "number", "N m", "all", "torque disturbance"}, TOCSIM_ALL(c.world.spec.noise.torque_std_Nm)},
    {{"noise.pose_std", "[number, number]", "m, rad", "with pose noise", "pose measurement noise (position, heading)"}, TOCSIM_IF(HasPoseNoise(c), Json::array({c.world.spec.noise.pose_std_m, c.world.spec.noise.pose_std_rad}))},
    {{"formation.settle_time", "number or null", "s", "formation", "t_f: F <= formation.tol from here on (ALGORITHM.md section 9)"}, TOCSIM_FORMATION(OptionalNumber(f->settle_time_s))},
    {{"formation.final_error_m", "number", "m", "formation", "F at the last tick"}, TOCSIM_FORMATION(f->final_error_m)},
    {{"formation.rms_error_last_s_m", "number", "m", "formation", "RMS of F over the last second"}, TOCSIM_FORMATION(f->rms_error_last_s_m)},
    {{"formation.max_error_m", "number", "m", "formation", "largest F"}, TOCSIM_FORMATION(f->max_error_m)},
    {{"formation.heading_error_max_rad", "number", "rad", "formation", "largest heading error against the slots"}, TOCSIM_FORMATION(f->heading_error_max_rad)},
    {{"formation.tol", "number", "m", "formation", "the settle band"}, TOCSIM_FORMATION(f->tol_m)},
    {{"formation.shape", "string", "", "formation", "the shape asked for (or offsets)"}, TOCSIM_FORMATION(c.world.spec.formation.shape_kind)},
    {{"formation.bandwidth", "number", "rad/s", "formation", "the slot tracker's w_n as resolved"}, TOCSIM_FORMATION(f->bandwidth_radps)},
    {{"formation.v_bound", "number", "m/s", "formation", "bound on the tracker's speed correction"}, TOCSIM_FORMATION(f->v_bound_mps)},
    {{"formation.w_bound", "number", "rad/s", "formation", "bound on its turn-rate correction"}, TOCSIM_FORMATION(f->w_bound_radps)},
    {{"formation.offsets", "list of [x, y]", "m", "formation", "each robot's slot in the leader's frame"}, TOCSIM_FORMATION(Offsets(c.world.spec.formation))},
    {{"formation.origin", "[x, y, yaw]", "m, m, rad", "formation", "the virtual leader's initial pose"}, TOCSIM_FORMATION(Json::array({c.world.spec.formation.origin.x_m, c.world.spec.formation.origin.y_m, c.world.spec.formation.origin.yaw_rad}))},
    {{"slip.max", "number", "m/s", "bullet", "largest wheel slip speed"}, TOCSIM_IF(c.s.has_slip, c.s.slip_max_mps)},
    {{"slip.rms", "number", "m/s", "bullet", "RMS wheel slip speed"}, TOCSIM_IF(c.s.has_slip, c.s.slip_rms_mps)},
    {{"energy.motor_work_J", "number", "J", "bullet", "work the motors did, at the mid-step joint speed: sum tau h (w_old + w_new) / 2"}, TOCSIM_RIGID(r->energy.motor_work_J)},
    {{"energy.integrator_J", "number", "J", "bullet", "the semi-implicit step's own term sum tau h (w_new - w_old) / 2: neither work nor loss"}, TOCSIM_RIGID(r->energy.integrator_J)},
    {{"energy.kinetic_change_J", "number", "J", "bullet", "change of kinetic energy"}, TOCSIM_RIGID(r->energy.kinetic_change_J)},
    {{"energy.potential_change_J", "number", "J", "bullet", "change of potential energy"}, TOCSIM_RIGID(r->energy.potential_change_J)},
    {{"energy.dissipated_J", "number", "J", "bullet", "motor work less the energy change: friction, rolling resistance, impacts"}, TOCSIM_RIGID(r->energy.dissipated_J)},
    {{"energy.created_max_J", "number", "J", "bullet", "largest energy gained beyond the motor work in one tick"}, TOCSIM_RIGID(r->energy.created_max_J)},
    {{"energy.created_max_t", "number", "s", "bullet", "start of that tick"}, TOCSIM_RIGID(r->energy.created_max_t_s)},
    {{"energy.created_ticks", "integer", "", "bullet", "ticks that gained more than 1e-5 J beyond the motor work"}, TOCSIM_RIGID(r->energy.created_ticks)},
    {{"energy.refined_ticks", "integer", "", "bullet", "ticks re-run with substeps"}, TOCSIM_RIGID(r->energy.refined_ticks)},
    {{"anomaly", "object or null", "", "all", "why the run stopped early; null when it ran its duration"}, TOCSIM_ALL(AnomalyJson(c.s.stop))},
    {{"anomaly.kind", "string", "", "all", "wheelie, nose_dive, tipped, airborne, unstable, nan or controller"}, nullptr},
    {{"anomaly.robot", "integer or null", "", "all", "the robot, null when no one robot is to blame"}, nullptr},
    {{"anomaly.t", "number", "s", "all", "time of the state that failed the check"}, nullptr},
    {{"anomaly.tick", "integer", "", "all", "its tick (the trace holds the ticks before it)"}, nullptr},
    {{"anomaly.pitch_deg", "number or null", "deg", "all", "base pitch, > 0 nose down"}, nullptr},
    {{"anomaly.roll_deg", "number or null", "deg", "all", "base roll, > 0 left side up"}, nullptr},
    {{"anomaly.z_m", "number or null", "m", "all", "base height"}, nullptr},
    {{"anomaly.detail", "string", "", "all", "what happened and what to change"}, nullptr},
    {{"support.wheel_load_fraction", "list of numbers", "", "bullet", "per robot: share of its weight on the driven wheels"}, TOCSIM_RIGID(SupportList(*r, &model::Support::wheel_load_fraction))},
    {{"support.slip_torque_Nm", "list of numbers", "N m", "bullet", "per robot: mu N r of the less loaded wheel"}, TOCSIM_RIGID(SupportList(*r, &model::Support::slip_torque_Nm))},
    {{"support.traction_time", "list of numbers", "s", "bullet", "per robot: least time to the reference's forward speed with each wheel's force at most mu times its load (load transfer included), or T*_i if longer"}, TOCSIM_RIGID(SupportList(*r, &model::Support::traction_time_s))},
    {{"support.traction_bound", "number", "s", "bullet", "max_i (d_i dt + traction_time_i): exact on a straight line with one caster, a guide otherwise"}, TOCSIM_RIGID(Number(r->traction_bound_s))},
    {{"robot_contacts.count", "integer", "", "bullet", "contact events between robots"}, TOCSIM_RIGID(r->contacts.count)},
    {{"robot_contacts.first_t", "number or null", "s", "bullet", "first touch"}, TOCSIM_RIGID(OptionalNumber(r->contacts.first_t_s))},
    {{"robot_contacts.max_impulse_Ns", "number", "N s", "bullet", "largest normal impulse between two robots in one tick"}, TOCSIM_RIGID(r->contacts.max_impulse_Ns)},
    {{"robot_contacts.max_force_N", "number", "N", "bullet", "that impulse over dt: the largest force averaged over a tick"}, TOCSIM_RIGID(r->contacts.max_force_N)},
    {{"robot_contacts.pairs", "list of [i, j]", "", "bullet", "the pairs that touched, in first-touch order"}, TOCSIM_RIGID(ContactPairs(r->contacts))},
    {{"warnings", "list of {kind, message}", "", "all", "each warning once: slip, slip_at_rest, tilt or robot_contact, and what to change (every front end prints them)"}, TOCSIM_ALL(WarningList(c.s.warnings))},
    {{"reference_wheel_speeds", "[number, number]", "rad/s", "all", "the leader's wheel speeds at t = 0 (right, left)"}, TOCSIM_ALL(ReferenceWheelSpeeds(c.world))},
    {{"reference_schedule", "list of {t, wR, wL}", "s, rad/s", "all", "the reference's piecewise-constant steps"}, TOCSIM_ALL(Schedule(c.world))},
    {{"graph.topology", "string", "", "all", "the communication graph's topology"}, TOCSIM_ALL(c.world.spec.topology)},
    {{"graph.directed", "boolean", "", "all", "edges are one-way"}, TOCSIM_ALL(c.world.spec.directed)},
    {{"graph.pinned", "list of integers", "", "all", "the robots that hear the leader"}, TOCSIM_ALL(c.world.graph.pinned_list())},
    {{"graph.edge_count", "integer", "", "all", "edges of the graph"}, TOCSIM_ALL(c.world.graph.edge_count())},
    {{"graph.edges", "list of [i, j]", "", "up to 200,000 edges", "the edges"}, TOCSIM_IF(c.world.graph.edge_count() <= kMaxListedEdges, Edges(c.world.graph))},
    {{"robot_file", "string", "", "all", "the robot's URDF, beside summary.json"}, TOCSIM_ALL(std::string(kRobotFile))},
    {{"wheel_joints", "[string, string]", "", "all", "the left and right wheel joints"}, TOCSIM_ALL(WheelJoints(c.world))},
  };
  return kRows;
}
// clang-format on

#undef TOCSIM_ALL
#undef TOCSIM_IF
#undef TOCSIM_FORMATION
#undef TOCSIM_RIGID

// the object at the dotted path's parent in `root`, created as needed, and the last part's name
Json* ParentOf(Json* root, std::string_view path, std::string* leaf) {
  Json* node = root;
  std::size_t start = 0;
  for (std::size_t dot = path.find('.'); dot != std::string_view::npos;
       dot = path.find('.', start)) {
    node = &(*node)[std::string(path.substr(start, dot - start))];
    start = dot + 1;
  }
  *leaf = std::string(path.substr(start));
  return node;
}

// which run it is: the first keys of summary.json and profile.json
Json RunIdentity(const model::RunSummary& s) {
  Json j;
  j["world"] = s.world;
  j["engine"] = s.engine;
  j["law"] = s.law;
  j["n_robots"] = s.n_robots;
  return j;
}

}  // namespace

const std::vector<SummaryField>& SummaryFields() {
  static const std::vector<SummaryField> kFields = [] {
    std::vector<SummaryField> fields;
    for (const Row& row : Table()) fields.push_back(row.field);
    return fields;
  }();
  return kFields;
}

const SummaryField* FindSummaryField(std::string_view path) {
  for (const SummaryField& f : SummaryFields()) {
    if (f.path == path) return &f;
  }
  return nullptr;
}

const std::vector<std::string>& SummaryNumberPaths() {
  static const std::vector<std::string> kPaths = [] {
    std::vector<std::string> paths;
    for (const SummaryField& f : SummaryFields()) {
      const bool number = f.type.rfind("number", 0) == 0 || f.type.rfind("integer", 0) == 0;
      if (number) paths.emplace_back(f.path);
    }
    return paths;
  }();
  return kPaths;
}

std::string SummaryFieldsMarkdown() {
  std::string out = "| field | type | unit | written by | meaning |\n|---|---|---|---|---|\n";
  for (const SummaryField& f : SummaryFields()) {
    out += "| `" + std::string(f.path) + "` | " + std::string(f.type) + " | " +
           std::string(f.unit) + " | " + std::string(f.engines) + " | " + std::string(f.meaning) +
           " |\n";
  }
  return out;
}

std::string SummaryJson(const model::RunSummary& summary, const model::World& world) {
  const Source source{summary, world};
  Json j = Json::object();
  for (const Row& row : Table()) {
    if (!row.write) continue;
    std::optional<Json> value = row.write(source);
    if (!value) continue;
    std::string leaf;
    (*ParentOf(&j, row.field.path, &leaf))[leaf] = std::move(*value);
  }
  return j.dump(2) + "\n";
}

std::string ProfileJson(const model::RunSummary& s) {
  Json j = RunIdentity(s);
  j["ticks"] = s.ticks;
  j["wall_time_s"] = s.wall_time_s;
  Json phases = Json::array();
  for (const model::PhaseTime& p : model::ProfileRows(s.profile, s.wall_time_s)) {
    const double share = s.wall_time_s > 0.0 ? p.seconds / s.wall_time_s : 0.0;
    phases.push_back({{"phase", p.name}, {"seconds", p.seconds}, {"share", share}});
  }
  j["phases"] = std::move(phases);
  return j.dump(2) + "\n";
}

namespace {

// the shortest decimal that reads back as exactly `v`, as a YAML scalar
YAML::Node Plain(double v) {
  char buf[32];
  return YAML::Node(std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr));
}

// the values drawn at random written in place of their distributions, so the copy repeats the
// run: a drawn robot key turns `robots` into the list of every robot's initial state
void ResolveDraws(const model::WorldSpec& spec, YAML::Node* root) {
  bool robots = false;
  for (const model::DrawnValue& d : spec.drawn) {
    if (d.key.starts_with("robots")) {
      robots = true;
      continue;
    }
    const std::size_t dot = d.key.find('.');
    if (dot == std::string::npos) {
      (*root)[d.key] = Plain(d.value);
    } else {
      (*root)[d.key.substr(0, dot)][d.key.substr(dot + 1)] = Plain(d.value);
    }
  }
  if (!robots) return;
  YAML::Node list(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < spec.robots.size(); ++i) {
    const model::InitialState& r = spec.robots[i];
    YAML::Node item;
    item.SetStyle(YAML::EmitterStyle::Flow);
    item["x"] = Plain(r.x_m);
    item["y"] = Plain(r.y_m);
    item["yaw"] = Plain(r.yaw_rad);
    item["v"] = Plain(r.v_mps);
    item["omega"] = Plain(r.omega_radps);
    // a heterogeneous team: each robot's own parameters, as drawn
    if (!spec.variations.empty()) {
      const model::RobotVariation& v = spec.variations[i];
      if (v.mass_scale != 1.0) item["mass_scale"] = Plain(v.mass_scale);
      if (v.wheel_radius_scale != 1.0) item["wheel_radius_scale"] = Plain(v.wheel_radius_scale);
      if (v.tau_max_Nm) item["tau_max"] = Plain(*v.tau_max_Nm);
      if (v.friction) item["friction"] = Plain(*v.friction);
    }
    list.push_back(item);
  }
  (*root)["robots"] = list;
}

}  // namespace

core::Result<std::string> RunFolderWorldYaml(const model::World& world) {
  std::string text;
  try {
    YAML::Node root = YAML::Load(world.spec.source_text);
    root["robot"] = std::string(kRobotFile);
    // the run's name, which would otherwise become the stem of the copy ("world")
    if (!root["name"]) root["name"] = world.spec.name;
    ResolveDraws(world.spec, &root);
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

namespace {

core::Result<std::string> ReadWhole(const std::string& from) {
  std::ifstream in(from, std::ios::binary);
  if (!in) return core::Internal("cannot read " + from + " to copy it into the run folder");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// robot.urdf, and the robot's mesh files into kMeshDir with the URDF's filenames pointing there
core::Status CopyRobot(const std::filesystem::path& dir, const model::World& world) {
  auto urdf = ReadWhole(world.robot_urdf_path());
  if (!urdf) return urdf.error();
  std::map<std::string, std::string> copied;  // mesh file -> its name in kMeshDir
  std::set<std::string> names;
  for (const model::Link& link : world.robot.links) {
    for (const model::Visual& v : link.visuals) {
      const model::Geometry& g = v.geometry;
      if (g.type != model::GeometryType::kMesh || copied.count(g.mesh_path) > 0) continue;
      std::string name = std::filesystem::path(g.mesh_path).filename().string();
      if (names.count(name) > 0) name = std::to_string(copied.size()) + "_" + name;
      names.insert(name);
      copied[g.mesh_path] = name;
      auto bytes = ReadWhole(g.mesh_path);
      if (!bytes) return bytes.error();
      std::filesystem::create_directories(In(dir, kMeshDir));
      if (auto s = core::WriteFileAtomically(In(dir, kMeshDir) / name, *bytes); !s) return s;
      // every quoted occurrence of the URI as a filename attribute
      const std::string to = std::string(kMeshDir) + "/" + name;
      bool found = false;
      for (const char q : {'"', '\''}) {
        const std::string from = std::string("filename=") + q + g.mesh_uri + q;
        for (std::size_t at = urdf->find(from); at != std::string::npos;
             at = urdf->find(from, at + 1)) {
          urdf->replace(at, from.size(), std::string("filename=") + q + to + q);
          found = true;
        }
      }
      if (!found) {
        return core::Internal("cannot point the copied robot.urdf at its mesh '" + g.mesh_uri +
                              "' (the URDF writes the filename in a form tocsim does not rewrite)");
      }
    }
  }
  return core::WriteFileAtomically(In(dir, kRobotFile), *urdf);
}

}  // namespace

core::Status WriteRunFolder(const std::filesystem::path& dir, const model::RunSummary& summary,
                            const model::World& world) {
  if (auto s = CopyRobot(dir, world); !s) return s;
  // the world, pointing at the copied robot, so `tocsim run DIR/world.yaml` reproduces the run
  {
    auto text = RunFolderWorldYaml(world);
    if (!text) return text.error();
    if (auto s = core::WriteFileAtomically(In(dir, kWorldFile), *text); !s) return s;
  }
  return core::WriteFileAtomically(In(dir, kSummaryFile), SummaryJson(summary, world));
}

// ---- reading it back ----

struct Summary::Document {
  nlohmann::json json;
  std::string text;
};

core::Result<Summary> Summary::Read(const std::filesystem::path& dir) {
  const std::filesystem::path path = In(dir, kSummaryFile);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return core::BadInput(
        path.string(), 0, "",
        "cannot read the run summary (is " + dir.string() + " a folder written by `tocsim run`?)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path.string());
}

core::Result<Summary> Summary::Parse(const std::string& text, const std::string& file) {
  auto doc = std::make_shared<Document>();
  try {
    doc->json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // the line of the byte the parser stopped at (a truncated file: its last line)
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    return core::BadInput(file, line, "",
                          "not valid JSON (truncated or corrupt?): " + std::string(e.what()));
  }
  if (!doc->json.is_object()) {
    return core::BadInput(file, 1, "", "not a JSON object (a summary.json from `tocsim run`)");
  }
  doc->text = text;
  return Summary(std::move(doc), file);
}

namespace {

// the value at a declared dotted path, or null when a part of the path is absent (or, unless
// `keep_null`, when the value is null)
const nlohmann::json* At(const nlohmann::json& root, std::string_view path,
                         bool keep_null = false) {
  // a path the table does not declare is a programming error: every reader spells the table's paths
  TOCSIM_CHECK(FindSummaryField(path) != nullptr);
  const nlohmann::json* node = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string part(path.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (!node->is_object()) return nullptr;
    const auto it = node->find(part);
    if (it == node->end()) return nullptr;
    node = &*it;
    if (dot == std::string_view::npos) return node->is_null() && !keep_null ? nullptr : node;
    start = dot + 1;
  }
}

std::optional<double> AsNumber(const nlohmann::json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string() && v.get<std::string>() == "inf") return HUGE_VAL;
  if (v.is_string() && v.get<std::string>() == "-inf") return -HUGE_VAL;
  return std::nullopt;
}

}  // namespace

const std::string& Summary::text() const { return doc_->text; }

std::vector<model::Warning> Summary::Warnings() const {
  std::vector<model::Warning> out;
  const nlohmann::json* v = At(doc_->json, "warnings");
  if (!v || !v->is_array()) return out;
  for (const nlohmann::json& w : *v) {
    if (w.is_string()) {
      out.push_back({"warning", w.get<std::string>()});
    } else if (w.is_object() && w.contains("kind") && w.at("kind").is_string() &&
               w.contains("message") && w.at("message").is_string()) {
      out.push_back({w.at("kind").get<std::string>(), w.at("message").get<std::string>()});
    }
  }
  return out;
}

bool Summary::Has(std::string_view path) const { return At(doc_->json, path) != nullptr; }

bool Summary::Present(std::string_view path) const {
  return At(doc_->json, path, /*keep_null=*/true) != nullptr;
}

std::optional<double> Summary::Number(std::string_view path) const {
  const nlohmann::json* v = At(doc_->json, path);
  return v ? AsNumber(*v) : std::nullopt;
}

core::Result<double> Summary::RequireNumber(std::string_view path) const {
  if (auto v = Number(path)) return *v;
  return core::BadInput(file_, 0, std::string(path), "missing, or not a number");
}

std::optional<std::uint64_t> Summary::Unsigned(std::string_view path) const {
  const nlohmann::json* v = At(doc_->json, path);
  if (!v || !v->is_number_unsigned()) return std::nullopt;
  return v->get<std::uint64_t>();
}

std::optional<std::string> Summary::Text(std::string_view path) const {
  const nlohmann::json* v = At(doc_->json, path);
  if (!v || !v->is_string()) return std::nullopt;
  return v->get<std::string>();
}

core::Result<std::string> Summary::RequireText(std::string_view path) const {
  if (auto v = Text(path)) return *v;
  return core::BadInput(file_, 0, std::string(path), "missing, or not a string");
}

core::Result<std::vector<double>> Summary::Numbers(std::string_view path) const {
  std::vector<double> out;
  const nlohmann::json* v = At(doc_->json, path);
  if (!v) return out;
  if (!v->is_array()) return core::BadInput(file_, 0, std::string(path), "must be a list");
  for (const nlohmann::json& e : *v) {
    const std::optional<double> x = AsNumber(e);
    if (!x) return core::BadInput(file_, 0, std::string(path), "must be a list of numbers");
    out.push_back(*x);
  }
  return out;
}

core::Result<std::vector<std::string>> Summary::Texts(std::string_view path) const {
  std::vector<std::string> out;
  const nlohmann::json* v = At(doc_->json, path);
  if (!v) return out;
  if (!v->is_array()) return core::BadInput(file_, 0, std::string(path), "must be a list");
  for (const nlohmann::json& e : *v) {
    if (!e.is_string())
      return core::BadInput(file_, 0, std::string(path), "must be a list of strings");
    out.push_back(e.get<std::string>());
  }
  return out;
}

core::Result<std::vector<std::array<double, 2>>> Summary::Pairs(std::string_view path) const {
  std::vector<std::array<double, 2>> out;
  const nlohmann::json* v = At(doc_->json, path);
  if (!v) return out;
  const auto bad = [&] {
    return core::BadInput(file_, 0, std::string(path), "must be a list of pairs of numbers");
  };
  if (!v->is_array()) return bad();
  for (const nlohmann::json& e : *v) {
    if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number()) return bad();
    out.push_back({e[0].get<double>(), e[1].get<double>()});
  }
  return out;
}

core::Result<std::vector<std::vector<double>>> Summary::Rows(
    std::string_view path, const std::vector<std::string>& keys) const {
  std::vector<std::vector<double>> out;
  const nlohmann::json* v = At(doc_->json, path);
  if (!v) return out;
  std::string names;
  for (const std::string& k : keys) names += (names.empty() ? "" : ", ") + k;
  const auto bad = [&] {
    return core::BadInput(file_, 0, std::string(path), "each entry needs numbers " + names);
  };
  if (!v->is_array()) return bad();
  for (const nlohmann::json& e : *v) {
    if (!e.is_object()) return bad();
    std::vector<double> row;
    for (const std::string& k : keys) {
      if (!e.contains(k) || !e.at(k).is_number()) return bad();
      row.push_back(e.at(k).get<double>());
    }
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace tocsim::io

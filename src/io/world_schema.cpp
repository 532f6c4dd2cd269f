#include "io/world_schema.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <utility>

#include "model/engine_kind.h"
#include "model/formation_spec.h"
#include "model/law.h"
#include "model/topology.h"

namespace tocsim::io {
namespace {

// the choices of the keys that name a table's row (laws, topologies, engines)
const std::string kLawRange = model::JoinNames(model::kLaws, " | ");
const std::string kTopologyRange = model::JoinNames(model::kTopologies, " | ");
const std::string kEngineRange = model::JoinNames(model::kEngines, " | ");
const std::string kShapeRange = [] {
  std::string out;
  for (const char* k : model::kShapeKinds) out += (out.empty() ? "" : " | ") + std::string(k);
  return out;
}();

// the spec member a plain key fills (WorldKey::field)
#define TOCSIM_FIELD(member) [](model::WorldSpec& s) -> FieldRef { return &s.member; }

// a default in parentheses is computed, not a value one could write
const std::vector<WorldKey> kKeys = {
    {"name", "string", "no '/', '\\', '.' or '..'", false, "(the file name)",
     "the run's name: its folder under runs/"},
    {"robot", "string", "a URDF file", true, "", "the robot, relative to the world file"},
    {"wheels", "map", "", false, "", "which URDF joints are the wheels"},
    {"wheels.left_joint", "string", "", false, "(by name)",
     "left wheel joint (default: the continuous joint named *left*)"},
    {"wheels.right_joint", "string", "", false, "(by name)",
     "right wheel joint (default: the continuous joint named *right*)"},
    {"tau_max", "number or distribution", "> 0", true, "", "torque limit per wheel (N m)",
     TOCSIM_FIELD(tau_max_Nm)},
    {"duration", "number", "> 0", true, "", "simulated time (s), a whole number of ticks",
     TOCSIM_FIELD(duration_s)},
    {"dt", "number", "> 0, <= duration", true, "",
     "control tick (s), torque held over it; at most 1e8 ticks", TOCSIM_FIELD(dt_s)},
    {"log_every", "integer", "1..1000000000", false, "1", "write every K-th tick to the trace",
     TOCSIM_FIELD(log_every)},
    {"output", "map", "", false, "", "what a run writes besides summary.json"},
    {"output.trace", "string", "csv | hdf5 | none", false, "csv",
     "the trace: trace.csv, trace.h5 (chunked, deflated; README, trace.h5) or none"},
    {"reference", "map or list", "", true, "",
     "the leader: {v, omega}, or a list of {t, v, omega} segments"},
    {"reference.v", "number", "", true, "", "leader's forward speed (m/s)"},
    {"reference.omega", "number", "", true, "", "leader's turn rate (rad/s)"},
    {"reference[].t", "number", ">= 0, increasing", true, "", "segment start (s); the first is 0"},
    {"reference[].v", "number", "", true, "", "segment's forward speed (m/s)"},
    {"reference[].omega", "number", "", true, "", "segment's turn rate (rad/s)"},
    {"controller", "map", "", false, "", "the law and its parameters"},
    {"controller.law", "string", kLawRange, false, "timeopt",
     "built-in law (docs/ALGORITHM.md section 4)", TOCSIM_FIELD(controller.law)},
    {"controller.gain", "number or auto", "> 0, <= 1e9", false, "1.0",
     "consensus gain k (1/s, eq. 20)"},
    {"controller.alpha_max", "number, auto or inf", "> 0", false, "auto",
     "cap on the law's scale alpha (auto: no overshoot)"},
    {"controller.assumed_speed_std", "number", ">= 0", false, "(noise.speed_std)",
     "the wheel-speed noise the law assumes (rad/s): relay's filter and slip margin",
     TOCSIM_FIELD(controller.assumed_speed_std_radps)},
    {"controller.assumed_torque_std", "number", ">= 0", false, "(noise.torque_std)",
     "the torque noise the law assumes (N m): relay's filter and slip margin",
     TOCSIM_FIELD(controller.assumed_torque_std_Nm)},
    {"controller.plugin", "string", "a .so path or a bare name", false, "(none)",
     "a law from a shared library, instead of law"},
    {"controller.isolate", "bool", "", false, "false", "plugin only: run it in a child process"},
    {"controller.deadline", "number", "> 0, <= 3600", false, "1.0",
     "isolated plugin: longest a tick may take (s)"},
    {"graph", "map", "", false, "", "who hears whom"},
    {"graph.topology", "string", kTopologyRange, false, "complete",
     "the edge pattern (custom: edges only)", TOCSIM_FIELD(topology)},
    {"graph.directed", "bool", "", false, "false", "edges one way only", TOCSIM_FIELD(directed)},
    {"graph.pinned", "list of robots", "non-empty", false, "[0]", "robots that hear the leader"},
    {"graph.edges", "list of [i, j]", "i != j", false, "[]", "extra edges: robot j hears robot i"},
    {"graph.remove", "list of [i, j]", "i != j", false, "[]",
     "edges taken out of the graph (each one of its edges)"},
    {"graph.center", "integer", "a robot", false, "0", "the hub of a star"},
    {"formation", "map", "", false, "",
     "a shape the team holds around a virtual leader (docs/ALGORITHM.md section 9)"},
    {"formation.shape", "list of [forward, left] or map", "one per robot", true, "",
     "slot offsets in the leader's frame (m), or a generator {kind, spacing}"},
    {"formation.shape.kind", "string", kShapeRange, true, "", "generator: the pattern",
     TOCSIM_FIELD(formation.shape_kind)},
    {"formation.shape.spacing", "number", "> 0, <= 1e6", false, "0.5",
     "generator: distance between neighbouring slots (m)", TOCSIM_FIELD(formation.spacing_m)},
    {"formation.shape.columns", "integer", "1..1000000", false, "(ceil(sqrt(count)))",
     "grid generator: slots per row", TOCSIM_FIELD(formation.columns)},
    {"formation.origin", "map", "", false, "(the first pinned robot's start pose)",
     "the virtual leader's pose at t = 0"},
    {"formation.origin.x", "number", "", false, "(the first pinned robot's)",
     "leader's start position (m)"},
    {"formation.origin.y", "number", "", false, "(the first pinned robot's)",
     "leader's start position (m)"},
    {"formation.origin.yaw", "number", "", false, "(the first pinned robot's)",
     "leader's start heading (rad)"},
    {"formation.bandwidth", "number or auto", "> 0, <= 1000", false, "auto",
     "tracker bandwidth w_n (1/s); auto: min(2, inner law rate / 2, sqrt(a_max / shape size))"},
    {"formation.damping", "number", "> 0, <= 100", false, "0.7", "tracker damping zeta",
     TOCSIM_FIELD(formation.damping)},
    {"formation.v_min", "number", "> 0, <= 1e3", false, "0.05",
     "floor on the slot speed in the tracker's gains (m/s)", TOCSIM_FIELD(formation.v_min_mps)},
    {"formation.tol", "number", "> 0, <= 1e6", false, "0.02",
     "settle band on the formation error F (m)", TOCSIM_FIELD(formation.tol_m)},
    {"formation.start", "string", "robots | slots", false, "robots",
     "slots: every robot starts at its slot with its slot's heading and speed"},
    {"robots", "list or map", "", true, "",
     "initial states, one per robot, or a grid {count, ...}"},
    {"robots[].x", "number or distribution", "", true, "", "initial position (m)"},
    {"robots[].y", "number or distribution", "", true, "", "initial position (m)"},
    {"robots[].yaw", "number or distribution", "", false, "0.0", "initial heading (rad)"},
    {"robots[].v", "number or distribution", "", false, "0.0", "initial forward speed (m/s)"},
    {"robots[].omega", "number or distribution", "", false, "0.0", "initial turn rate (rad/s)"},
    {"robots[].mass_scale", "number or distribution", "> 0", false, "1.0",
     "heterogeneous team: every link's mass and inertia times this"},
    {"robots[].wheel_radius_scale", "number or distribution", "> 0", false, "1.0",
     "heterogeneous team: the wheels' radius times this (their mass kept)"},
    {"robots[].tau_max", "number or distribution", "> 0", false, "(tau_max)",
     "heterogeneous team: this robot's torque limit per wheel (N m)"},
    {"robots[].friction", "number or distribution", ">= 0", false, "(ground.friction)",
     "heterogeneous team, Bullet: its links' ground friction (a URDF <contact> still wins)"},
    {"robots.count", "integer", "1..1000000", true, "", "grid: number of robots"},
    {"robots.columns", "integer", ">= 1", false, "(ceil(sqrt(count)))", "grid: robots per row"},
    {"robots.spacing", "number", "> 0", false, "1.0", "grid: distance between neighbours (m)"},
    {"robots.yaw", "number or distribution", "", false, "0.0",
     "grid: heading of every robot (rad)"},
    {"robots.v", "number, [first, last] or distribution", "", false, "0.0",
     "grid: forward speed, spread linearly over the robots (m/s)"},
    {"robots.omega", "number, [first, last] or distribution", "", false, "0.0",
     "grid: turn rate, spread linearly over the robots (rad/s)"},
    {"robots.mass_scale", "number or distribution", "> 0", false, "1.0",
     "grid: every robot's robots[].mass_scale, or drawn per robot"},
    {"robots.wheel_radius_scale", "number or distribution", "> 0", false, "1.0",
     "grid: every robot's robots[].wheel_radius_scale, or drawn per robot"},
    {"robots.tau_max", "number or distribution", "> 0", false, "(tau_max)",
     "grid: every robot's robots[].tau_max, or drawn per robot (N m)"},
    {"robots.friction", "number or distribution", ">= 0", false, "(ground.friction)",
     "grid: every robot's robots[].friction, or drawn per robot"},
    {"noise", "map", "", false, "", "sensor and actuator noise"},
    {"noise.seed", "integer", ">= 0", false, "1", "random seed", TOCSIM_FIELD(noise.seed)},
    {"noise.speed_std", "number", ">= 0", false, "0.0",
     "std of the noise on measured wheel speeds (rad/s)", TOCSIM_FIELD(noise.speed_std_radps)},
    {"noise.torque_std", "number", ">= 0", false, "0.0",
     "std of the noise added to the clamped torque (N m)", TOCSIM_FIELD(noise.torque_std_Nm)},
    {"noise.pose_std", "[m, rad]", "each >= 0", false, "[0.0, 0.0]",
     "std of the noise on the measured pose a law sees: position (m), heading (rad)"},
    {"convergence", "map", "", false, "", "when the team counts as converged"},
    {"convergence.tol", "number", "> 0, < 1", false, "0.02",
     "t_c: first time after which E <= tol E0 for good", TOCSIM_FIELD(tol)},
    {"model", "map", "", false, "", "the ideal model's options"},
    {"model.wheel_inertia", "bool", "", false, "false", "add each wheel's spin inertia to c1",
     TOCSIM_FIELD(wheel_inertia)},
    {"engine", "string", kEngineRange, false, "ideal",
     "the paper's equations or Bullet rigid bodies", TOCSIM_FIELD(engine)},
    {"ground", "map", "", false, "", "Bullet: ground contact for links whose URDF gives none"},
    {"ground.friction", "number or distribution", ">= 0", false, "1.0",
     "Coulomb mu: tangential force <= mu N", TOCSIM_FIELD(ground.friction)},
    {"ground.rolling_friction", "number", ">= 0", false, "0.0",
     "a length c (m): rolling resisted by a torque c N", TOCSIM_FIELD(ground.rolling_friction)},
    {"ground.spinning_friction", "number", ">= 0", false, "0.0",
     "a length c (m): spinning about the normal resisted by c N",
     TOCSIM_FIELD(ground.spinning_friction)},
    {"ground.restitution", "number", ">= 0", false, "0.0",
     "bounce: normal velocity after / before an impact", TOCSIM_FIELD(ground.restitution)},
    {"bullet", "map", "", false, "", "Bullet solver settings (ignored by the ideal engine)"},
    {"bullet.solver_iterations", "integer", "1..10000", false, "50",
     "cap on sequential-impulse iterations per step", TOCSIM_FIELD(bullet.solver_iterations)},
    {"bullet.solver_tolerance", "number", ">= 0", false, "1.0e-6",
     "stop early once no row changes a velocity by more (m/s); 0: always the cap",
     TOCSIM_FIELD(bullet.solver_tolerance_mps)},
    {"bullet.substeps", "integer", "1..1000", false, "1",
     "physics steps per control tick (torque held across them)", TOCSIM_FIELD(bullet.substeps)},
    {"bullet.contact_erp", "number", "> 0", false, "0.2",
     "share of a contact's penetration removed per step", TOCSIM_FIELD(bullet.contact_erp)},
    {"bullet.max_joint_speed", "number", "> 0", false, "10000",
     "Bullet's cap on any joint rate (rad/s)", TOCSIM_FIELD(bullet.max_joint_speed_radps)},
    {"bullet.robot_friction", "number", ">= 0", false, "0.0",
     "Coulomb mu between two robots' links; 0: frictionless", TOCSIM_FIELD(bullet.robot_friction)},
    {"bullet.refine_substeps", "integer", "0..10000", false, "20",
     "substeps per substep when a tick is re-run (slip reversal, energy gain); 0: never",
     TOCSIM_FIELD(bullet.refine_substeps)},
};
#undef TOCSIM_FIELD

// what an unknown name of a key with choices is called in its error
const std::vector<ChoiceWords> kChoiceWords = {
    {"controller.law", "law", "built-in laws", model::kPluginHint},
    {"graph.topology", "topology", "topologies", ""},
    {"formation.shape.kind", "shape", "shapes", ""},
    {"formation.start", "start", "starts", ""},
    {"engine", "engine", "engines", ""},
    {"output.trace", "trace format", "formats", ""},
};

// what a range error adds for the keys whose bound needs a word more
const std::vector<std::pair<std::string_view, std::string_view>> kRangeNotes = {
    {"controller.gain", "1/s"},
    {"controller.deadline", "s"},
    {"convergence.tol", "a fraction of the initial error"},
    {"formation.bandwidth", "1/s"},
    {"formation.tol", "m"},
};

// the parts of `text` between the separators
std::vector<std::string_view> SplitOn(std::string_view text, std::string_view sep) {
  std::vector<std::string_view> out;
  while (!text.empty()) {
    const std::size_t at = text.find(sep);
    out.push_back(text.substr(0, at));
    if (at == std::string_view::npos) break;
    text.remove_prefix(at + sep.size());
  }
  return out;
}

// the whole of `text` as a number
std::optional<double> NumberText(std::string_view text) {
  if (text.empty() || text.size() > 32) return std::nullopt;
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string Cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// "required", a computed default without its parentheses, or the value (in backticks for Markdown)
std::string DefaultText(const WorldKey& k, bool markdown) {
  if (k.required) return "required";
  if (k.default_value.empty()) return "";
  const std::string_view d = k.default_value;
  if (d.front() == '(') return std::string(d.substr(1, d.size() - 2));
  std::string out(d);
  if (markdown) out.insert(out.begin(), '`'), out.push_back('`');
  return out;
}

}  // namespace

const std::vector<WorldKey>& WorldKeys() { return kKeys; }

std::pair<std::string_view, std::string_view> SplitKey(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  if (dot == std::string_view::npos) return {"", path};
  return {path.substr(0, dot), path.substr(dot + 1)};
}

namespace {
// drawn per robot (initial states and variations) or once per run (tau_max, ground.friction)
constexpr std::string_view kRandomisable[] = {"tau_max",
                                              "robots[].x",
                                              "robots[].y",
                                              "robots[].yaw",
                                              "robots[].v",
                                              "robots[].omega",
                                              "robots[].mass_scale",
                                              "robots[].wheel_radius_scale",
                                              "robots[].tau_max",
                                              "robots[].friction",
                                              "robots.yaw",
                                              "robots.v",
                                              "robots.omega",
                                              "robots.mass_scale",
                                              "robots.wheel_radius_scale",
                                              "robots.tau_max",
                                              "robots.friction",
                                              "ground.friction"};
}  // namespace

bool IsRandomisable(const WorldKey& k) {
  return std::find(std::begin(kRandomisable), std::end(kRandomisable), k.path) !=
         std::end(kRandomisable);
}

std::string RandomisableKeys() {
  std::string out;
  for (std::string_view k : kRandomisable) out += (out.empty() ? "" : ", ") + std::string(k);
  return out;
}

std::vector<std::string> WorldChildKeys(std::string_view parent, bool required_only) {
  std::vector<std::string> out;
  for (const WorldKey& k : kKeys) {
    const auto [p, name] = SplitKey(k.path);
    if (p == parent && (!required_only || k.required)) out.emplace_back(name);
  }
  return out;
}

NumericRange RangeOf(const WorldKey& k) {
  NumericRange r;
  for (const std::string_view clause : SplitOn(k.range, ", ")) {
    if (const std::size_t dots = clause.find(".."); dots != std::string_view::npos) {
      const std::string_view lo = clause.substr(0, dots), hi = clause.substr(dots + 2);
      if (NumberText(lo) && NumberText(hi)) {
        r.lo = RangeBound{*NumberText(lo), true, lo};
        r.hi = RangeBound{*NumberText(hi), true, hi};
        r.interval = true;
      }
      continue;
    }
    const std::size_t space = clause.find(' ');
    if (space == std::string_view::npos) continue;
    const std::string_view op = clause.substr(0, space), number = clause.substr(space + 1);
    const std::optional<double> v = NumberText(number);
    if (!v) continue;
    if (op == ">" || op == ">=") r.lo = RangeBound{*v, op == ">=", number};
    if (op == "<" || op == "<=") r.hi = RangeBound{*v, op == "<=", number};
  }
  return r;
}

ChoiceWords ChoiceWordsOf(const WorldKey& k) {
  for (const ChoiceWords& w : kChoiceWords) {
    if (w.path == k.path) return w;
  }
  const std::string_view name = SplitKey(k.path).second;
  return {k.path, name, "choices", ""};
}

std::string_view RangeNote(const WorldKey& k) {
  for (const auto& [path, note] : kRangeNotes) {
    if (path == k.path) return note;
  }
  return "";
}

std::string_view UnitOf(const WorldKey& k) {
  // the first parenthesis of the doc whose text up to a comma is a unit: "(1/s, eq. 20)" -> 1/s
  static constexpr std::string_view kUnits[] = {"s",   "m",  "m/s", "m/s^2", "rad", "rad/s",
                                                "1/s", "kg", "N m", "N",     "Hz",  "kg m^2"};
  std::string_view doc = k.doc;
  for (std::size_t open = doc.find('('); open != std::string_view::npos;
       open = doc.find('(', open + 1)) {
    const std::size_t close = doc.find(')', open);
    if (close == std::string_view::npos) break;
    std::string_view inside = doc.substr(open + 1, close - open - 1);
    inside = inside.substr(0, inside.find(','));
    for (const std::string_view unit : kUnits) {
      if (inside == unit) return unit;
    }
  }
  return "";
}

std::vector<std::string> ChoicesOf(const WorldKey& k) {
  const std::vector<std::string_view> parts = SplitOn(k.range, " | ");
  if (parts.size() < 2) return {};
  return {parts.begin(), parts.end()};
}

const WorldKey* FindWorldKey(std::string_view path) {
  // list indices stand as [] in the table
  std::string pattern;
  for (std::size_t i = 0; i < path.size(); ++i) {
    pattern += path[i];
    if (path[i] != '[') continue;
    while (i + 1 < path.size() && path[i + 1] != ']') ++i;
  }
  for (const WorldKey& k : kKeys) {
    if (k.path == pattern) return &k;
  }
  return nullptr;
}

bool HasValueDefault(const WorldKey& k) {
  return !k.required && !k.default_value.empty() && k.default_value.front() != '(';
}

std::string WorldKeysMarkdown() {
  std::string out = "| key | type | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const WorldKey& k : kKeys) {
    out += "| `" + std::string(k.path) + "` | " + Cell(k.type) + " | " + Cell(k.range) + " | " +
           Cell(DefaultText(k, true)) + " | " + Cell(k.doc) + " |\n";
  }
  return out;
}

std::string WorldKeysText() {
  std::string out;
  for (const WorldKey& k : kKeys) {
    std::string line = "  " + std::string(k.path);
    line.resize(std::max<std::size_t>(line.size() + 1, 28), ' ');
    line += std::string(k.type);
    if (!k.range.empty()) line += " (" + std::string(k.range) + ")";
    const std::string d = DefaultText(k, false);
    if (!d.empty()) line += k.required ? ", required" : ", default " + d;
    out += line + ": " + std::string(k.doc) + "\n";
  }
  return out;
}

}  // namespace tocsim::io

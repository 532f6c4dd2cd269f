#include "io/world_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <type_traits>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "core/check.h"
#include "core/text.h"
#include "io/text_file.h"
#include "io/urdf_reader.h"
#include "io/world_checks.h"
#include "io/world_patch.h"
#include "io/world_random.h"
#include "io/world_schema.h"
#include "io/yaml_document.h"
#include "model/topology.h"

namespace tocsim::io {
namespace {

using core::BadInput;
using core::Diagnostic;
namespace fs = std::filesystem;

// limits that keep a run within memory: the metrics keep ~20 bytes per tick, a graph 4 bytes per
// edge
constexpr double kMaxTicks = 1e8;
constexpr double kMaxEdges = 5e7;

using core::DidYouMean;

// the keys allowed and required under a map, from the schema table (io/world_schema.h)
std::vector<std::string> Allowed(std::string_view parent) { return WorldChildKeys(parent); }
std::vector<std::string> Required(std::string_view parent) { return WorldChildKeys(parent, true); }

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// the table's row of a key the reader reads: a key missing from the table is a programmer error
const WorldKey& Row(const std::string& key) {
  const WorldKey* row = FindWorldKey(key);
  TOCSIM_CHECK(row != nullptr);
  return *row;
}

// what `v` breaks of the key's numeric range (io/world_schema.h), "" when it is inside; an upper
// bound is said with the key's note (its unit, what it is a fraction of)
std::string OutOfRange(const WorldKey& k, double v) {
  const NumericRange r = RangeOf(k);
  if (r.interval && (v < r.lo->value || v > r.hi->value)) {
    return "must be between " + std::string(r.lo->text) + " and " + std::string(r.hi->text);
  }
  if (r.lo && (r.lo->inclusive ? v < r.lo->value : !(v > r.lo->value))) {
    if (r.lo->value == 0.0) return r.lo->inclusive ? "must not be negative" : "must be positive";
    return (r.lo->inclusive ? "must be at least " : "must be above ") + std::string(r.lo->text);
  }
  if (r.hi && (r.hi->inclusive ? v > r.hi->value : !(v < r.hi->value))) {
    const std::string_view note = RangeNote(k);
    return (r.hi->inclusive ? "must be at most " : "must be below ") + std::string(r.hi->text) +
           (note.empty() ? "" : " (" + std::string(note) + ")");
  }
  return "";
}

// the shortest decimal that reads back as exactly `v`
std::string Shortest(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// Walks the YAML tree and keeps the first error; every accessor is a no-op after it. Plain keys
// are read through Key, which takes the type, range and default from the schema table.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  bool failed() const { return error_.has_value(); }
  const Diagnostic& error() const { return *error_; }

  static int Line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

  void Fail(const YAML::Node& at, const std::string& key, const std::string& msg) {
    FailAt(Line(at), key, msg);
  }
  void FailAt(int line, const std::string& key, const std::string& msg) {
    if (!error_) error_ = BadInput(file_, line, key, msg);
  }

  // checks that `map` is a map whose keys are all in `allowed` and that `required` are present
  bool Keys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed,
            const std::vector<std::string>& required) {
    if (failed()) return false;
    if (!map.IsMap()) {
      Fail(map, path.empty() ? "world" : path, "expected a map of keys");
      return false;
    }
    std::vector<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        Fail(it->first, Dotted(path, key), "duplicate key (YAML keeps only one of them)");
        return false;
      }
      seen.push_back(key);
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        Fail(it->first, Dotted(path, key),
             "unknown key" + DidYouMean(key, allowed) + "; allowed here: " + Join(allowed));
        return false;
      }
    }
    for (const auto& key : required) {
      if (!map[key]) {
        Fail(map, Dotted(path, key), "missing required key");
        return false;
      }
    }
    return true;
  }

  // the map `path` of the world (its keys checked against the table), or an empty map when the
  // file has none: its keys then take the table's defaults
  YAML::Node Block(const YAML::Node& root, const std::string& path) {
    const YAML::Node n = root[path];
    if (!n) return YAML::Node(YAML::NodeType::Map);
    Keys(n, path, Allowed(path), Required(path));
    return n;
  }

  static std::string Dotted(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  // key `name` of `map` (at `path`), or the table's default when it is absent: an undefined node
  // when the default is computed, or there is none
  static YAML::Node Value(const YAML::Node& map, const std::string& path, const std::string& name) {
    if (const YAML::Node n = map[name]) return n;
    const WorldKey& row = Row(Dotted(path, name));
    if (!HasValueDefault(row)) return YAML::Node(YAML::NodeType::Undefined);
    return YAML::Load(std::string(row.default_value));
  }

  // key `name` of `map` (at `path`) read as the table's type, checked against its range; when
  // absent, its table default (a computed default or none leaves *out as it is)
  template <typename T>
  bool Key(const YAML::Node& map, const std::string& path, const std::string& name, T* out) {
    if (failed()) return false;
    const YAML::Node n = Value(map, path, name);
    if (!n.IsDefined()) return true;
    return Read(n, Dotted(path, name), out);
  }

  // the stream values written as distributions are drawn from (io/world_random.h), and where the
  // drawn values are kept
  void SetDraws(std::uint64_t seed, std::vector<model::DrawnValue>* drawn) {
    draws_.emplace(seed);
    drawn_ = drawn;
  }

  // a value of `d` for `key`, kept in the spec's drawn values
  bool Draw(const YAML::Node& n, const std::string& key, const Distribution& d, double* out) {
    bool too_narrow = false;
    const double v = draws_->Draw(d, &too_narrow);
    if (too_narrow) {
      Fail(n, key, d.Text() + " has no value in its bounds in a million tries; widen them");
      return false;
    }
    drawn_->push_back({key, v, d.Text()});
    *out = v;
    return true;
  }

  // a randomisable key written as a distribution: the distribution, or nullopt after an error
  std::optional<Distribution> DistributionAt(const YAML::Node& n, const std::string& key) {
    if (failed()) return std::nullopt;
    const WorldKey* row = FindWorldKey(key);
    if (row == nullptr || !IsRandomisable(*row)) {
      Fail(n, key,
           "expected a finite number, got a map (only these keys may be drawn at random: " +
               RandomisableKeys() + ")");
      return std::nullopt;
    }
    auto d = ReadDistribution(n, key, file_);
    if (!d) {
      if (!error_) error_ = d.error();
      return std::nullopt;
    }
    return *d;
  }

  bool Number(const YAML::Node& n, const std::string& key, double* out) {
    if (failed()) return false;
    if (n.IsMap() && draws_) {
      const std::optional<Distribution> d = DistributionAt(n, key);
      return d && Draw(n, key, *d, out);
    }
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      Fail(n, key, "expected a finite number, got '" + Text(n) + "'");
      return false;
    }
    *out = v;
    return true;
  }

  bool Integer(const YAML::Node& n, const std::string& key, long long* out) {
    if (failed()) return false;
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
      Fail(n, key, "expected an integer, got '" + Text(n) + "'");
      return false;
    }
    *out = v;
    return true;
  }

  // the table's numeric range of `key` (io/world_schema.h); `written` is the value as the file
  // has it
  bool InRange(const YAML::Node& n, const std::string& key, double v, const std::string& written) {
    const std::string wrong = OutOfRange(Row(key), v);
    if (wrong.empty()) return true;
    Fail(n, key, wrong + ", got " + written);
    return false;
  }

  bool Read(const YAML::Node& n, const std::string& key, double* out) {
    double v = 0.0;
    if (!Number(n, key, &v)) return false;
    // a drawn value is checked as a written one would be, and the message says it was drawn
    const std::string written =
        n.IsMap() ? Shortest(v) + " (drawn from " + drawn_->back().distribution + ")" : Text(n);
    if (!InRange(n, key, v, written)) return false;
    *out = v;
    return true;
  }

  bool Read(const YAML::Node& n, const std::string& key, long long* out) {
    long long v = 0;
    if (!Integer(n, key, &v) || !InRange(n, key, static_cast<double>(v), std::to_string(v))) {
      return false;
    }
    *out = v;
    return true;
  }

  // int and std::uint64_t keys: their table ranges lie within the type
  template <typename T>
  requires(std::is_integral_v<T> && !std::is_same_v<T, bool> &&
           !std::is_same_v<T, long long>) bool Read(const YAML::Node& n, const std::string& key,
                                                    T* out) {
    long long v = 0;
    if (!Read(n, key, &v)) return false;
    TOCSIM_CHECK(std::in_range<T>(v));
    *out = static_cast<T>(v);
    return true;
  }

  bool Read(const YAML::Node& n, const std::string& key, bool* out) {
    if (failed()) return false;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      Fail(n, key, "expected true or false, got '" + Text(n) + "'");
      return false;
    }
    *out = v;
    return true;
  }

  // a key whose range lists names ("ideal | bullet") takes one of them
  bool Read(const YAML::Node& n, const std::string& key, std::string* out) {
    if (failed()) return false;
    if (!n.IsScalar() || n.Scalar().empty()) {
      Fail(n, key, "expected a non-empty string");
      return false;
    }
    const WorldKey* row = FindWorldKey(key);
    const std::vector<std::string> names = row ? ChoicesOf(*row) : std::vector<std::string>{};
    if (!names.empty() && std::find(names.begin(), names.end(), n.Scalar()) == names.end()) {
      const ChoiceWords w = ChoiceWordsOf(*row);
      Fail(n, key,
           core::UnknownName(std::string(w.one), n.Scalar(), std::string(w.many), names,
                             std::string(w.note)));
      return false;
    }
    *out = n.Scalar();
    return true;
  }

  // set only when the file gives the key: its default is computed by whoever reads the spec
  bool Read(const YAML::Node& n, const std::string& key, std::optional<double>* out) {
    double v = 0.0;
    if (!Read(n, key, &v)) return false;
    *out = v;
    return true;
  }

  // robot index in [0, n)
  bool Robot(const YAML::Node& n, const std::string& key, int n_robots, int* out) {
    long long v = 0;
    if (!Integer(n, key, &v)) return false;
    if (v < 0 || v >= n_robots) {
      Fail(n, key,
           "robot " + std::to_string(v) + " does not exist (the world has " +
               std::to_string(n_robots) + " robots, numbered 0 to " + std::to_string(n_robots - 1) +
               ")");
      return false;
    }
    *out = static_cast<int>(v);
    return true;
  }

  bool Pair(const YAML::Node& n, const std::string& key, int n_robots, model::Edge* out) {
    if (failed()) return false;
    if (!n.IsSequence() || n.size() != 2) {
      Fail(n, key, "expected a pair of robot indices [i, j]");
      return false;
    }
    return Robot(n[0], key + "[0]", n_robots, &out->first) &&
           Robot(n[1], key + "[1]", n_robots, &out->second);
  }

  static std::string Text(const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "nothing";
  }

 private:
  std::string file_;
  std::optional<Draws> draws_;
  std::vector<model::DrawnValue>* drawn_ = nullptr;
  std::optional<Diagnostic> error_;
};

// every key directly under `parent` whose row binds a member of the spec (WorldKey::field), in
// the table's order: read as the member's type, checked against the row's range and choices, the
// row's default when absent
void ReadBound(Reader& rd, const YAML::Node& map, std::string_view parent, model::WorldSpec* spec) {
  for (const WorldKey& k : WorldKeys()) {
    if (k.field == nullptr || rd.failed()) continue;
    const std::pair<std::string_view, std::string_view> split = SplitKey(k.path);
    if (split.first != parent) continue;
    const std::string path(split.first), name(split.second);  // (a lambda cannot capture a
                                                              // structured binding in clang 14)
    std::visit([&](auto* out) { rd.Key(map, path, name, out); }, k.field(*spec));
  }
}

void ReadReference(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  if (node.IsMap()) {
    if (!rd.Keys(node, "reference", Allowed("reference"), Required("reference"))) return;
    model::ReferenceSegment seg;
    rd.Key(node, "reference", "v", &seg.v_mps);
    rd.Key(node, "reference", "omega", &seg.omega_radps);
    spec->reference = {seg};
    return;
  }
  if (!node.IsSequence() || node.size() == 0) {
    rd.Fail(node, "reference",
            "expected {v: .., omega: ..} or a list of {t: .., v: .., omega: ..}");
    return;
  }
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string key = "reference[" + std::to_string(k) + "]";
    const YAML::Node item = node[k];
    if (!rd.Keys(item, key, Allowed("reference[]"), Required("reference[]"))) return;
    model::ReferenceSegment seg;
    rd.Key(item, key, "t", &seg.t_s);
    rd.Key(item, key, "v", &seg.v_mps);
    rd.Key(item, key, "omega", &seg.omega_radps);
    if (rd.failed()) return;
    if (k == 0 && seg.t_s != 0.0) {
      rd.Fail(item["t"], key + ".t", "the first reference segment must start at t: 0");
      return;
    }
    if (k > 0 && !(seg.t_s > spec->reference.back().t_s)) {
      rd.Fail(item["t"], key + ".t", "segment times must increase");
      return;
    }
    spec->reference.push_back(seg);
  }
}

// a number, or a [first, last] range spread linearly over the robots of a grid
bool ReadSpread(Reader& rd, const YAML::Node& node, const std::string& key, double* lo,
                double* hi) {
  if (node.IsSequence()) {
    if (node.size() != 2) {
      rd.Fail(node, key, "expected a number or a [first, last] range");
      return false;
    }
    return rd.Number(node[0], key + "[0]", lo) && rd.Number(node[1], key + "[1]", hi);
  }
  if (!rd.Number(node, key, lo)) return false;
  *hi = *lo;
  return true;
}

// a robot's variation keys (robots[].mass_scale, ...) at `path` of `map`, in that order; the
// grid's map gives every robot the same value or draws one per robot
model::RobotVariation ReadVariation(Reader& rd, const YAML::Node& map, const std::string& path,
                                    const std::string& key_of_robot = "") {
  model::RobotVariation v;
  double tau = std::numeric_limits<double>::quiet_NaN(), friction = tau;
  const auto key = [&](const char* name, double* out) {
    if (key_of_robot.empty()) {
      rd.Key(map, path, name, out);
      return;
    }
    // a grid key: the written value, or a draw per robot under the robot's own key
    const YAML::Node n = map[name];
    if (!n || rd.failed()) return;
    if (n.IsMap()) {
      const std::optional<Distribution> d = rd.DistributionAt(n, path + "." + name);
      double drawn = 0.0;
      if (d && rd.Draw(n, key_of_robot + name, *d, &drawn) &&
          rd.InRange(n, path + "." + name, drawn,
                     Shortest(drawn) + " (drawn from " + d->Text() + ")")) {
        *out = drawn;
      }
      return;
    }
    rd.Key(map, path, name, out);
  };
  key("mass_scale", &v.mass_scale);
  key("wheel_radius_scale", &v.wheel_radius_scale);
  key("tau_max", &tau);
  key("friction", &friction);
  if (!std::isnan(tau)) v.tau_max_Nm = tau;
  if (!std::isnan(friction)) v.friction = friction;
  return v;
}

// a variation that repeats the world's value is none, and a team without one is identical
// robots: it runs, byte for byte, as the same world without the keys
void KeepVariations(model::WorldSpec* spec) {
  for (model::RobotVariation& v : spec->variations) {
    if (v.tau_max_Nm == spec->tau_max_Nm) v.tau_max_Nm.reset();
    if (v.friction == spec->ground.friction) v.friction.reset();
  }
  const bool any =
      std::any_of(spec->variations.begin(), spec->variations.end(),
                  [](const model::RobotVariation& v) { return v != model::RobotVariation{}; });
  if (!any) spec->variations.clear();
}

// robots as a list of initial states
void ReadRobotList(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  if (node.size() == 0) {
    rd.Fail(node, "robots", "the world needs at least one robot");
    return;
  }
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string key = "robots[" + std::to_string(k) + "]";
    const YAML::Node item = node[k];
    if (!rd.Keys(item, key, Allowed("robots[]"), Required("robots[]"))) return;
    model::InitialState s;
    rd.Key(item, key, "x", &s.x_m);
    rd.Key(item, key, "y", &s.y_m);
    rd.Key(item, key, "yaw", &s.yaw_rad);
    rd.Key(item, key, "v", &s.v_mps);
    rd.Key(item, key, "omega", &s.omega_radps);
    spec->robots.push_back(s);
    spec->variations.push_back(ReadVariation(rd, item, key));
  }
}

// a grid generator for large teams
void ReadRobotGrid(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  if (!rd.Keys(node, "robots", Allowed("robots"), Required("robots"))) return;
  long long count = 0;
  double spacing = 0.0, yaw = 0.0, v_lo = 0.0, v_hi = 0.0, w_lo = 0.0, w_hi = 0.0;
  if (!rd.Key(node, "robots", "count", &count)) return;
  long long columns = static_cast<long long>(std::ceil(std::sqrt(static_cast<double>(count))));
  rd.Key(node, "robots", "columns", &columns);
  rd.Key(node, "robots", "spacing", &spacing);
  // yaw, v and omega written as distributions are drawn per robot, below
  const auto drawn = [&](const char* name) -> std::optional<Distribution> {
    const YAML::Node n = node[name];
    if (!n || !n.IsMap()) return std::nullopt;
    return rd.DistributionAt(n, std::string("robots.") + name);
  };
  const std::optional<Distribution> yaw_d = drawn("yaw"), v_d = drawn("v"), w_d = drawn("omega");
  if (!yaw_d) rd.Key(node, "robots", "yaw", &yaw);
  if (!rd.failed() && !v_d) {
    ReadSpread(rd, Reader::Value(node, "robots", "v"), "robots.v", &v_lo, &v_hi);
  }
  if (!rd.failed() && !w_d) {
    ReadSpread(rd, Reader::Value(node, "robots", "omega"), "robots.omega", &w_lo, &w_hi);
  }
  if (rd.failed()) return;
  for (long long k = 0; k < count; ++k) {
    const double f = count > 1 ? static_cast<double>(k) / static_cast<double>(count - 1) : 0.0;
    model::InitialState s;
    s.x_m = spacing * static_cast<double>(k % columns);
    s.y_m = -spacing * static_cast<double>(k / columns);
    s.yaw_rad = yaw;
    s.v_mps = v_lo + f * (v_hi - v_lo);
    s.omega_radps = w_lo + f * (w_hi - w_lo);
    // robot by robot, yaw, v, omega: the order of the draws
    const std::string key = "robots[" + std::to_string(k) + "].";
    if (yaw_d) rd.Draw(node["yaw"], key + "yaw", *yaw_d, &s.yaw_rad);
    if (v_d) rd.Draw(node["v"], key + "v", *v_d, &s.v_mps);
    if (w_d) rd.Draw(node["omega"], key + "omega", *w_d, &s.omega_radps);
    spec->robots.push_back(s);
    spec->variations.push_back(ReadVariation(rd, node, "robots", key));
  }
}

void ReadRobots(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  if (node.IsSequence()) {
    ReadRobotList(rd, node, spec);
  } else {
    ReadRobotGrid(rd, node, spec);
  }
}

// what the graph block says, before the topology is expanded
struct GraphKeys {
  std::vector<int> pinned{0};
  std::vector<model::Edge> extra, remove;
  int center = 0;
};

// graph.edges or graph.remove: pairs of two different robots
bool ReadEdgeList(Reader& rd, const YAML::Node& node, const std::string& list, int n,
                  std::vector<model::Edge>* out) {
  const YAML::Node e = node[list];
  if (!e) return true;
  const std::string key = "graph." + list;
  if (!e.IsSequence()) {
    rd.Fail(e, key, "expected a list of [i, j] pairs");
    return false;
  }
  for (std::size_t k = 0; k < e.size(); ++k) {
    model::Edge pair;
    const std::string item = key + "[" + std::to_string(k) + "]";
    if (!rd.Pair(e[k], item, n, &pair)) return false;
    if (pair.first == pair.second) {
      rd.Fail(e[k], item, "an edge needs two different robots");
      return false;
    }
    out->push_back(pair);
  }
  return true;
}

bool ReadGraphKeys(Reader& rd, const YAML::Node& node, model::WorldSpec* spec, GraphKeys* g) {
  const int n = static_cast<int>(spec->robots.size());
  spec->key_lines["graph"] = Reader::Line(node);
  if (!rd.Keys(node, "graph", Allowed("graph"), {})) return false;
  ReadBound(rd, node, "graph", spec);  // topology, directed
  if (node["center"]) rd.Robot(node["center"], "graph.center", n, &g->center);
  if (const YAML::Node p = node["pinned"]; p && !rd.failed()) {
    if (!p.IsSequence() || p.size() == 0) {
      rd.Fail(p, "graph.pinned", "expected a non-empty list of robot indices");
      return false;
    }
    g->pinned.clear();
    for (std::size_t k = 0; k < p.size(); ++k) {
      int i = 0;
      if (!rd.Robot(p[k], "graph.pinned[" + std::to_string(k) + "]", n, &i)) return false;
      g->pinned.push_back(i);
    }
  }
  if (rd.failed() || !ReadEdgeList(rd, node, "edges", n, &g->extra) ||
      !ReadEdgeList(rd, node, "remove", n, &g->remove)) {
    return false;
  }
  if (model::FindTopology(spec->topology) == model::Topology::kCustom && g->extra.empty()) {
    rd.Fail(node, "graph.edges", "topology custom needs a non-empty edge list");
    return false;
  }
  return true;
}

// the topology's directed edges {i, j} (j receives i), before the extra and removed ones
std::vector<model::Edge> TopologyEdges(model::Topology t, int n, int center) {
  std::vector<model::Edge> edges;
  switch (t) {
    case model::Topology::kComplete:
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          if (i != j) edges.emplace_back(i, j);
        }
      }
      break;
    case model::Topology::kRing:
      for (int i = 0; i < n && n > 1; ++i) edges.emplace_back(i, (i + 1) % n);
      break;
    case model::Topology::kPath:
      for (int i = 0; i + 1 < n; ++i) edges.emplace_back(i, i + 1);
      break;
    case model::Topology::kStar:
      for (int j = 0; j < n; ++j) {
        if (j != center) edges.emplace_back(center, j);
      }
      break;
    case model::Topology::kCustom:
      break;  // the edges alone
  }
  return edges;
}

void ReadGraph(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  const int n = static_cast<int>(spec->robots.size());
  GraphKeys g;
  if (node && !ReadGraphKeys(rd, node, spec, &g)) return;
  if (rd.failed()) return;
  const model::Topology topology = *model::FindTopology(spec->topology);  // checked above
  if (topology == model::Topology::kComplete && static_cast<double>(n) * (n - 1) > kMaxEdges) {
    rd.FailAt(spec->LineOf("graph") > 0 ? spec->LineOf("graph") : spec->LineOf("robots"),
              "graph.topology",
              "a complete graph of " + std::to_string(n) + " robots has " +
                  std::to_string(static_cast<double>(n) * (n - 1)) + " edges, more than the " +
                  std::to_string(static_cast<long long>(kMaxEdges)) +
                  " allowed; use ring, path, star or custom for large teams");
    return;
  }
  std::vector<model::Edge> edges = TopologyEdges(topology, n, g.center);
  // undirected: each edge both ways (the complete graph has them already: not twice its n^2)
  const std::size_t own = topology == model::Topology::kComplete ? 0 : edges.size();
  edges.insert(edges.end(), g.extra.begin(), g.extra.end());
  if (!spec->directed) {
    const std::size_t m = edges.size();
    for (std::size_t k = 0; k < m; ++k) {
      if (k >= own && k < m - g.extra.size()) continue;
      edges.emplace_back(edges[k].second, edges[k].first);
    }
  }
  if (g.remove.empty()) {
    // nothing to remove: no edge set (13-31 s and 0.8 GB for a complete graph of 3,500 robots)
    spec->edges = std::move(edges);
    spec->pinned = std::move(g.pinned);
    return;
  }
  std::vector<model::Edge> present = edges;
  std::sort(present.begin(), present.end());
  for (std::size_t k = 0; k < g.remove.size(); ++k) {
    const auto [i, j] = g.remove[k];
    if (std::binary_search(present.begin(), present.end(), g.remove[k])) continue;
    rd.Fail(node["remove"][k], "graph.remove[" + std::to_string(k) + "]",
            "[" + std::to_string(i) + ", " + std::to_string(j) + "] is not an edge of the " +
                spec->topology + " graph of " + std::to_string(n) +
                " robots (with graph.edges), so there is nothing to remove");
    return;
  }
  std::vector<model::Edge> removed(g.remove.begin(), g.remove.end());
  if (!spec->directed) {
    for (const auto& [i, j] : g.remove) removed.emplace_back(j, i);
  }
  std::sort(removed.begin(), removed.end());
  std::erase_if(edges, [&](const model::Edge& e) {
    return std::binary_search(removed.begin(), removed.end(), e);
  });
  spec->edges = std::move(edges);
  spec->pinned = std::move(g.pinned);
}

// controller.isolate and controller.deadline: a plugin in a child process
// (control/isolated_plugin.h)
void ReadIsolation(Reader& rd, const YAML::Node& node, model::ControllerSpec* c) {
  for (const char* key : {"isolate", "deadline"}) {
    if (node[key] && !node["plugin"]) {
      rd.Fail(node[key], std::string("controller.") + key, "applies only to a plugin");
      return;
    }
  }
  rd.Key(node, "controller", "isolate", &c->plugin_isolate);
  if (node["deadline"] && !c->plugin_isolate) {
    rd.Fail(node["deadline"], "controller.deadline", "needs isolate: true");
    return;
  }
  rd.Key(node, "controller", "deadline", &c->plugin_deadline_s);
}

// controller.plugin: a law from a shared library instead of controller.law
void ReadPlugin(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  model::ControllerSpec& c = spec->controller;
  std::string path;
  spec->key_lines["controller.plugin"] = Reader::Line(node["plugin"]);
  if (!rd.Read(node["plugin"], "controller.plugin", &path)) return;
  // a bare name (no '/') stays as written: the loader looks it up (control/plugin_controller.h)
  c.plugin_path = fs::path(path).is_absolute() || path.find('/') == std::string::npos
                      ? path
                      : (fs::path(spec->file).parent_path() / path).lexically_normal().string();
  c.law.clear();  // the plugin is the law
}

// controller.gain: auto or a number in the table's range
void ReadGain(Reader& rd, const YAML::Node& node, model::ControllerSpec* c) {
  const YAML::Node g = Reader::Value(node, "controller", "gain");
  if (g.IsScalar() && g.Scalar() == "auto") {
    c->gain_auto = true;
  } else {
    rd.Read(g, "controller.gain", &c->gain);
  }
}

// controller.alpha_max: auto, inf (or .inf) or a positive number
void ReadAlphaMax(Reader& rd, const YAML::Node& node, model::ControllerSpec* c) {
  const YAML::Node a = Reader::Value(node, "controller", "alpha_max");
  const std::string s = a.IsScalar() ? a.Scalar() : "";
  double v = 0.0;
  const bool number = a.IsScalar() && YAML::convert<double>::decode(a, v);
  if (s == "auto") {
    c->alpha_max_mode = model::ControllerSpec::AlphaMax::kAuto;
  } else if (s == "inf" || s == ".inf" || (number && std::isinf(v) && v > 0)) {
    c->alpha_max_mode = model::ControllerSpec::AlphaMax::kInf;
  } else if (!number || !(v > 0.0)) {
    rd.Fail(a, "controller.alpha_max",
            "expected auto, inf or a positive number, got '" + Reader::Text(a) + "'");
  } else {
    c->alpha_max_mode = model::ControllerSpec::AlphaMax::kValue;
    c->alpha_max_value = v;
  }
}

void ReadController(Reader& rd, const YAML::Node& root, model::WorldSpec* spec) {
  model::ControllerSpec& c = spec->controller;
  const YAML::Node node = rd.Block(root, "controller");
  if (rd.failed()) return;
  ReadIsolation(rd, node, &c);
  if (node["law"]) spec->key_lines["controller.law"] = Reader::Line(node["law"]);
  if (node["law"] && node["plugin"]) {
    rd.Fail(node["law"], "controller.law", "give either law or plugin, not both");
    return;
  }
  // law (a name of the law table) and the noise the law assumes (absent: the world's, factory)
  ReadBound(rd, node, "controller", spec);
  if (node["plugin"] && !rd.failed()) ReadPlugin(rd, node, spec);
  if (!rd.failed()) ReadGain(rd, node, &c);
  if (!rd.failed()) ReadAlphaMax(rd, node, &c);
}

core::Result<model::WorldSpec> ReadWorldTree(const YAML::Node& root, const std::string& source,
                                             const std::string& file);

}  // namespace

core::Result<model::WorldSpec> ParseWorldSpec(const std::string& yaml_text, const std::string& file,
                                              const model::WorldOverrides& overrides) {
  // the text itself: UTF-8, one document, bounded nesting (io/text_file.h, io/yaml_document.h)
  if (auto s = CheckUtf8(yaml_text, file); !s) return s.error();
  auto root_or = LoadSingleYamlDocument(yaml_text, file);
  if (!root_or) return root_or.error();
  YAML::Node root = *root_or;
  if (overrides.empty()) return ReadWorldTree(root, yaml_text, file);
  if (!root.IsMap()) return BadInput(file, 1, "", "a world file must be a YAML map of keys");
  for (const model::WorldOverride& o : overrides) {
    if (auto s = ApplyOverride(root, o); !s) return s.error();
  }
  // the text that runs is the patched tree; its nodes keep the file's lines for the reader
  YAML::Emitter out;
  out << root;
  const std::string patched = std::string(out.c_str()) + "\n";
  if (auto s = CheckUtf8(patched, "--set"); !s) return s.error();
  auto spec = ReadWorldTree(root, patched, file);
  if (!spec) return model::Relocate(spec.error(), overrides);
  spec->overrides = overrides;
  return spec;
}

namespace {

// the run's name: it becomes a folder under runs/, so it must not climb out of it
void ReadName(Reader& rd, const YAML::Node& root, model::WorldSpec* spec) {
  spec->name = fs::path(spec->file).stem().string();
  if (!root["name"] || !rd.Read(root["name"], "name", &spec->name)) return;
  if (spec->name.find('/') != std::string::npos || spec->name.find('\\') != std::string::npos ||
      spec->name == "." || spec->name == "..") {
    rd.Fail(root["name"], "name",
            "'" + spec->name + "' is used as a folder name: no '/', '\\', '.' or '..'");
  } else if (HasControlCharacter(spec->name)) {
    rd.Fail(root["name"], "name",
            "holds a control character (a newline, a tab, an escape); a name is one line of text");
  }
}

// the robot's URDF, relative to the world file, and its wheel joints
void ReadRobotFile(Reader& rd, const YAML::Node& root, model::WorldSpec* spec) {
  std::string robot;
  spec->key_lines["robot"] = Reader::Line(root["robot"]);
  if (rd.Key(root, "", "robot", &robot)) {
    spec->robot_urdf_as_written = robot;
    spec->robot_urdf =
        fs::path(robot).is_absolute()
            ? robot
            : (fs::path(spec->file).parent_path() / robot).lexically_normal().string();
  }
  const YAML::Node w = rd.Block(root, "wheels");
  rd.Key(w, "wheels", "left_joint", &spec->left_joint);
  rd.Key(w, "wheels", "right_joint", &spec->right_joint);
}

// tau_max, duration, dt and log_every; dt no longer than duration, a whole and bounded number of
// ticks
core::Status ReadTiming(Reader& rd, const YAML::Node& root, model::WorldSpec* spec) {
  // every bound top-level key: tau_max, duration, dt, log_every and engine (its name checked
  // against the engines); then what ties dt to duration
  ReadBound(rd, root, "", spec);
  if (!rd.failed() && spec->dt_s > spec->duration_s) {
    rd.Fail(root["dt"], "dt",
            "dt (" + root["dt"].Scalar() + " s) is longer than duration (" +
                root["duration"].Scalar() + " s)");
  }
  if (!rd.failed() && spec->duration_s / spec->dt_s > kMaxTicks) {
    rd.Fail(root["dt"], "dt",
            "duration / dt is " + std::to_string(spec->duration_s / spec->dt_s) +
                " ticks; at most " + std::to_string(static_cast<long long>(kMaxTicks)) +
                " are allowed (use a longer dt or a shorter duration)");
  }
  if (!rd.failed()) {
    if (auto st = CheckWholeTicks(spec->duration_s, spec->dt_s, spec->file,
                                  Reader::Line(root["duration"]), "duration");
        !st) {
      return st;
    }
  }
  return core::Ok{};
}

// output.trace: one of the table's choices
void ReadOutput(Reader& rd, const YAML::Node& root, model::WorldSpec* spec) {
  std::string format;
  if (!rd.Key(rd.Block(root, "output"), "output", "trace", &format)) return;
  spec->trace_format = format == "hdf5"   ? model::TraceFormat::kHdf5
                       : format == "none" ? model::TraceFormat::kNone
                                          : model::TraceFormat::kCsv;
}

// the maps whose keys are all bound to the spec's members (the table's defaults when absent)
void ReadOptionBlocks(Reader& rd, const YAML::Node& root, model::WorldSpec* spec) {
  for (const char* block : {"noise", "convergence", "model", "ground", "bullet"}) {
    ReadBound(rd, rd.Block(root, block), block, spec);
  }
}

// noise.pose_std: [m, rad], both >= 0
void ReadPoseStd(Reader& rd, const YAML::Node& nz, model::NoiseSpec* noise) {
  if (!nz || !nz.IsMap() || rd.failed()) return;
  const YAML::Node n = nz["pose_std"];
  if (!n) return;
  if (!n.IsSequence() || n.size() != 2) {
    rd.Fail(n, "noise.pose_std", "expected [position std (m), heading std (rad)]");
    return;
  }
  if (rd.Number(n[0], "noise.pose_std[0]", &noise->pose_std_m) &&
      rd.Number(n[1], "noise.pose_std[1]", &noise->pose_std_rad) &&
      (noise->pose_std_m < 0.0 || noise->pose_std_rad < 0.0)) {
    rd.Fail(n, "noise.pose_std", "must not be negative");
  }
}

// formation.shape: explicit [forward, left] offsets, one per robot, or a generator
void ReadShape(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  const int n = static_cast<int>(spec->robots.size());
  model::FormationSpec* f = &spec->formation;
  spec->key_lines["formation.shape"] = Reader::Line(node);
  if (node.IsSequence()) {
    f->shape_kind = "offsets";
    if (static_cast<int>(node.size()) != n) {
      rd.Fail(node, "formation.shape",
              "gives " + std::to_string(node.size()) + " offsets for " + std::to_string(n) +
                  " robots; give one [forward, left] pair per robot");
      return;
    }
    for (std::size_t k = 0; k < node.size(); ++k) {
      const std::string key = "formation.shape[" + std::to_string(k) + "]";
      if (!node[k].IsSequence() || node[k].size() != 2) {
        rd.Fail(node[k], key, "expected a [forward, left] pair (m)");
        return;
      }
      Eigen::Vector2d d;
      if (!rd.Number(node[k][0], key + "[0]", &d[0]) || !rd.Number(node[k][1], key + "[1]", &d[1]))
        return;
      f->offsets.push_back(d);
    }
    return;
  }
  if (!rd.Keys(node, "formation.shape", Allowed("formation.shape"), Required("formation.shape")))
    return;
  ReadBound(rd, node, "formation.shape", spec);  // kind (one of the shapes), spacing, columns
  if (!rd.failed() && node["columns"] && f->shape_kind != "grid") {
    rd.Fail(node["columns"], "formation.shape.columns", "applies only to kind: grid");
    return;
  }
  if (!rd.failed()) f->offsets = model::ShapeOffsets(f->shape_kind, n, f->spacing_m, f->columns);
}

// formation: the shape, the leader's origin, the tracker's gains and where the robots start
void ReadFormation(Reader& rd, const YAML::Node& root, model::WorldSpec* spec) {
  if (!root["formation"]) return;
  const YAML::Node node = rd.Block(root, "formation");
  if (rd.failed()) return;
  model::FormationSpec& f = spec->formation;
  f.enabled = true;
  spec->key_lines["formation"] = Reader::Line(root["formation"]);
  ReadShape(rd, node["shape"], spec);
  if (rd.failed()) return;
  // the leader starts at the first pinned robot unless told otherwise
  const model::InitialState& first = spec->robots[static_cast<std::size_t>(spec->pinned.front())];
  f.origin = {first.x_m, first.y_m, first.yaw_rad};
  if (const YAML::Node o = node["origin"]) {
    // the keys not given keep the first pinned robot's
    if (!rd.Keys(o, "formation.origin", Allowed("formation.origin"), {})) return;
    rd.Key(o, "formation.origin", "x", &f.origin.x_m);
    rd.Key(o, "formation.origin", "y", &f.origin.y_m);
    rd.Key(o, "formation.origin", "yaw", &f.origin.yaw_rad);
  }
  const YAML::Node bw = Reader::Value(node, "formation", "bandwidth");
  f.bandwidth_auto = bw.IsScalar() && bw.Scalar() == "auto";
  double number = 0.0;
  if (!f.bandwidth_auto && !YAML::convert<double>::decode(bw, number)) {
    rd.Fail(bw, "formation.bandwidth",
            "expected auto or a positive number, got '" + Reader::Text(bw) + "'");
    return;
  }
  if (!f.bandwidth_auto) rd.Read(bw, "formation.bandwidth", &f.bandwidth_radps);
  ReadBound(rd, node, "formation", spec);  // damping, v_min, tol
  std::string start;
  rd.Key(node, "formation", "start", &start);
  f.start_at_slots = start == "slots";
}

core::Result<model::WorldSpec> ReadWorldTree(const YAML::Node& root, const std::string& source,
                                             const std::string& file) {
  Reader rd(file);
  model::WorldSpec spec;
  spec.file = file;
  spec.source_text = source;
  if (!root.IsMap()) return BadInput(file, 1, "", "a world file must be a YAML map of keys");
  if (!rd.Keys(root, "", Allowed(""), Required(""))) return rd.error();
  // values written as distributions are drawn from the run's seed, read here ahead of the noise
  // block (a bad seed is reported there)
  std::uint64_t seed = spec.noise.seed;
  if (const YAML::Node nz = root["noise"]; nz && nz.IsMap() && nz["seed"]) {
    long long v = 0;
    if (nz["seed"].IsScalar() && YAML::convert<long long>::decode(nz["seed"], v) && v >= 0) {
      seed = static_cast<std::uint64_t>(v);
    }
  }
  rd.SetDraws(seed, &spec.drawn);
  ReadName(rd, root, &spec);
  ReadRobotFile(rd, root, &spec);
  if (auto st = ReadTiming(rd, root, &spec); !st) return st.error();
  if (!rd.failed()) ReadReference(rd, root["reference"], &spec);
  spec.key_lines["robots"] = Reader::Line(root["robots"]);
  if (!rd.failed()) ReadRobots(rd, root["robots"], &spec);
  if (!rd.failed()) ReadController(rd, root, &spec);
  if (!rd.failed()) ReadGraph(rd, root["graph"], &spec);
  if (!rd.failed()) ReadOptionBlocks(rd, root, &spec);
  if (!rd.failed()) ReadOutput(rd, root, &spec);
  if (!rd.failed()) ReadPoseStd(rd, root["noise"], &spec.noise);
  if (!rd.failed()) ReadFormation(rd, root, &spec);
  if (rd.failed()) return rd.error();
  KeepVariations(&spec);
  return spec;
}

// a length as "0.123"
std::string Meters(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// a formation's slots at least a wheel track (2 b) apart, and with `start: slots` every robot at
// its slot, heading along it at its speed (ALGORITHM.md section 9)
core::Status PlaceFormation(model::World* world) {
  model::WorldSpec& s = world->spec;
  model::FormationSpec& f = s.formation;
  if (!f.enabled) return core::Ok{};
  const double track = 2.0 * world->params.b_m;
  for (std::size_t i = 0; i < f.offsets.size(); ++i) {
    for (std::size_t j = i + 1; j < f.offsets.size(); ++j) {
      const double d = (f.offsets[i] - f.offsets[j]).norm();
      if (d >= track) continue;
      return BadInput(s.file, s.LineOf("formation.shape"), "formation.shape",
                      "the slots of robots " + std::to_string(i) + " and " + std::to_string(j) +
                          " are " + Meters(d) + " m apart, closer than the robot's wheel track (" +
                          Meters(track) + " m): the robots would collide");
    }
  }
  if (!f.start_at_slots) return core::Ok{};
  const model::ReferenceSegment& ref = s.ReferenceAt(0.0);
  const model::LeaderState leader{f.origin, ref.v_mps, ref.omega_radps};
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const model::Slot slot = model::SlotOf(leader, f.offsets[i]);
    s.robots[i] = {slot.pose.x_m, slot.pose.y_m, slot.pose.yaw_rad, slot.v_mps, slot.omega_radps};
  }
  return core::Ok{};
}

}  // namespace

core::Result<model::World> LoadWorldFromText(const std::string& yaml_text, const std::string& path,
                                             const model::WorldOverrides& overrides) {
  auto spec = ParseWorldSpec(yaml_text, path, overrides);
  if (!spec) return spec.error();
  model::World world;
  world.spec = std::move(spec.value());
  const model::WorldSpec& s = world.spec;

  // the robot: the URDF path is relative to the world file
  if (!IsRegularFile(s.robot_urdf)) {
    return model::Relocate(
        BadInput(s.file, s.LineOf("robot"), "robot",
                 "the URDF '" + s.robot_urdf_as_written + "' does not exist or is not a file" +
                     (s.robot_urdf != s.robot_urdf_as_written ? " (looked for " + s.robot_urdf + ")"
                                                              : std::string())),
        s.overrides);
  }
  auto robot = ReadUrdfFile(s.robot_urdf, s.robot_urdf, s.left_joint, s.right_joint);
  if (!robot) {
    core::Diagnostic d = robot.error();
    // a wheel joint named in the world but missing in the URDF is the world's mistake
    if (d.key.rfind("wheels.", 0) == 0) {
      d.message += " (" + s.robot_urdf + ")";
      d.file = s.file;
      d.line = s.LineOf("robot");
    }
    return model::Relocate(d, s.overrides);
  }
  world.robot = std::move(robot.value());
  auto params = model::DeriveParams(world.robot);
  if (!params) return params.error();
  world.params = *params;
  model::ResolveVariations(&world);  // a heterogeneous team: each robot's own parameters
  if (auto st = CheckWorldScales(world); !st) return st.error();
  if (auto st = PlaceFormation(&world); !st) return model::Relocate(st.error(), s.overrides);

  // the graph, and Theorem 1's condition: every robot reachable from a pinned robot
  world.graph = model::Graph::FromEdges(static_cast<int>(s.robots.size()), s.edges, s.pinned);
  const std::vector<int> unreachable = world.graph.UnreachableFromPinned();
  if (!unreachable.empty()) {
    std::string list;
    for (std::size_t k = 0; k < unreachable.size() && k < 20; ++k) {
      list += (k ? ", " : "") + std::to_string(unreachable[k]);
    }
    if (unreachable.size() > 20)
      list += ", ... (" + std::to_string(unreachable.size()) + " in all)";
    return model::Relocate(
        BadInput(s.file, s.LineOf("graph"), "graph",
                 "consensus is impossible: robot(s) " + list +
                     " cannot be reached from a pinned robot; add edges or pin them"),
        s.overrides);
  }
  return world;
}

core::Result<model::WorldSpec> ReadWorldSpecFile(const std::string& path,
                                                 const model::WorldOverrides& overrides) {
  auto text = ReadInputFile(path, path, "world");
  if (!text) return text.error();
  return ParseWorldSpec(*text, path, overrides);
}

core::Result<model::World> LoadWorld(const std::string& path,
                                     const model::WorldOverrides& overrides) {
  auto text = ReadInputFile(path, path, "world");
  if (!text) return text.error();
  return LoadWorldFromText(*text, path, overrides);
}

}  // namespace tocsim::io

#include "io/world_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/text.h"
#include "io/text_file.h"
#include "io/urdf_reader.h"
#include "io/world_checks.h"
#include "io/world_schema.h"
#include "io/yaml_document.h"

namespace tocsim::io {
namespace {

using core::BadInput;
using core::Diagnostic;
namespace fs = std::filesystem;

// limits that keep a run within memory: the metrics keep ~20 bytes per tick, a graph 4 bytes per
// edge
constexpr double kMaxTicks = 1e8;
constexpr double kMaxEdges = 5e7;
// a consensus gain k (1/s) beyond this overflows k e in the law (eq. 20) long before it means
// anything
constexpr double kMaxGain = 1e9;

using core::DidYouMean;

// the keys allowed and required under a map, from the schema table (io/world_schema.h)
std::vector<std::string> Allowed(std::string_view parent) { return WorldChildKeys(parent); }
std::vector<std::string> Required(std::string_view parent) { return WorldChildKeys(parent, true); }

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Walks the YAML tree and keeps the first error; every accessor is a no-op after it.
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

  static std::string Dotted(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  bool Number(const YAML::Node& n, const std::string& key, double* out) {
    if (failed()) return false;
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      Fail(n, key, "expected a finite number, got '" + Text(n) + "'");
      return false;
    }
    *out = v;
    return true;
  }

  bool Positive(const YAML::Node& n, const std::string& key, double* out) {
    if (!Number(n, key, out)) return false;
    if (!(*out > 0.0)) {
      Fail(n, key, "must be positive, got " + Text(n));
      return false;
    }
    return true;
  }

  bool NonNegative(const YAML::Node& n, const std::string& key, double* out) {
    if (!Number(n, key, out)) return false;
    if (*out < 0.0) {
      Fail(n, key, "must not be negative, got " + Text(n));
      return false;
    }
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

  // an integer in [lo, hi]
  bool IntegerIn(const YAML::Node& n, const std::string& key, long long lo, long long hi,
                 int* out) {
    long long v = 0;
    if (!Integer(n, key, &v)) return false;
    if (v < lo || v > hi) {
      Fail(n, key,
           "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " +
               std::to_string(v));
      return false;
    }
    *out = static_cast<int>(v);
    return true;
  }

  bool Bool(const YAML::Node& n, const std::string& key, bool* out) {
    if (failed()) return false;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      Fail(n, key, "expected true or false, got '" + Text(n) + "'");
      return false;
    }
    *out = v;
    return true;
  }

  bool String(const YAML::Node& n, const std::string& key, std::string* out) {
    if (failed()) return false;
    if (!n.IsScalar() || n.Scalar().empty()) {
      Fail(n, key, "expected a non-empty string");
      return false;
    }
    *out = n.Scalar();
    return true;
  }

  bool Choice(const YAML::Node& n, const std::string& key, const std::vector<std::string>& options,
              std::string* out) {
    if (!String(n, key, out)) return false;
    if (std::find(options.begin(), options.end(), *out) == options.end()) {
      Fail(n, key, "'" + *out + "' is not one of: " + Join(options) + DidYouMean(*out, options));
      return false;
    }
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
  std::optional<Diagnostic> error_;
};

void ReadReference(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  if (node.IsMap()) {
    if (!rd.Keys(node, "reference", Allowed("reference"), Required("reference"))) return;
    model::ReferenceSegment seg;
    rd.Number(node["v"], "reference.v", &seg.v_mps);
    rd.Number(node["omega"], "reference.omega", &seg.omega_radps);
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
    rd.NonNegative(item["t"], key + ".t", &seg.t_s);
    rd.Number(item["v"], key + ".v", &seg.v_mps);
    rd.Number(item["omega"], key + ".omega", &seg.omega_radps);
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

void ReadRobots(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  if (node.IsSequence()) {
    if (node.size() == 0) {
      rd.Fail(node, "robots", "the world needs at least one robot");
      return;
    }
    for (std::size_t k = 0; k < node.size(); ++k) {
      const std::string key = "robots[" + std::to_string(k) + "]";
      const YAML::Node item = node[k];
      if (!rd.Keys(item, key, Allowed("robots[]"), Required("robots[]"))) return;
      model::InitialState s;
      rd.Number(item["x"], key + ".x", &s.x_m);
      rd.Number(item["y"], key + ".y", &s.y_m);
      if (item["yaw"]) rd.Number(item["yaw"], key + ".yaw", &s.yaw_rad);
      if (item["v"]) rd.Number(item["v"], key + ".v", &s.v_mps);
      if (item["omega"]) rd.Number(item["omega"], key + ".omega", &s.omega_radps);
      spec->robots.push_back(s);
    }
    return;
  }
  // a grid generator for large teams
  if (!rd.Keys(node, "robots", Allowed("robots"), Required("robots"))) {
    return;
  }
  long long count = 0, columns = 0;
  double spacing = 1.0, yaw = 0.0, v_lo = 0.0, v_hi = 0.0, w_lo = 0.0, w_hi = 0.0;
  if (!rd.Integer(node["count"], "robots.count", &count)) return;
  if (count < 1 || count > 1000000) {
    rd.Fail(node["count"], "robots.count", "must be between 1 and 1000000");
    return;
  }
  columns = static_cast<long long>(std::ceil(std::sqrt(static_cast<double>(count))));
  if (node["columns"]) {
    if (!rd.Integer(node["columns"], "robots.columns", &columns)) return;
    if (columns < 1) {
      rd.Fail(node["columns"], "robots.columns", "must be at least 1");
      return;
    }
  }
  if (node["spacing"]) rd.Positive(node["spacing"], "robots.spacing", &spacing);
  if (node["yaw"]) rd.Number(node["yaw"], "robots.yaw", &yaw);
  if (node["v"]) ReadSpread(rd, node["v"], "robots.v", &v_lo, &v_hi);
  if (node["omega"]) ReadSpread(rd, node["omega"], "robots.omega", &w_lo, &w_hi);
  if (rd.failed()) return;
  for (long long k = 0; k < count; ++k) {
    const double f = count > 1 ? static_cast<double>(k) / static_cast<double>(count - 1) : 0.0;
    model::InitialState s;
    s.x_m = spacing * static_cast<double>(k % columns);
    s.y_m = -spacing * static_cast<double>(k / columns);
    s.yaw_rad = yaw;
    s.v_mps = v_lo + f * (v_hi - v_lo);
    s.omega_radps = w_lo + f * (w_hi - w_lo);
    spec->robots.push_back(s);
  }
}

void ReadGraph(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  const int n = static_cast<int>(spec->robots.size());
  std::vector<int> pinned{0};
  std::vector<model::Edge> extra, remove;
  int center = 0;
  if (node) {
    spec->graph_line = Reader::Line(node);
    if (!rd.Keys(node, "graph", Allowed("graph"), {})) {
      return;
    }
    if (node["topology"]) {
      rd.Choice(node["topology"], "graph.topology", {"complete", "ring", "path", "star", "custom"},
                &spec->topology);
    }
    if (node["directed"]) rd.Bool(node["directed"], "graph.directed", &spec->directed);
    if (node["center"]) rd.Robot(node["center"], "graph.center", n, &center);
    if (const YAML::Node p = node["pinned"]) {
      if (!p.IsSequence() || p.size() == 0) {
        rd.Fail(p, "graph.pinned", "expected a non-empty list of robot indices");
        return;
      }
      pinned.clear();
      for (std::size_t k = 0; k < p.size(); ++k) {
        int i = 0;
        if (!rd.Robot(p[k], "graph.pinned[" + std::to_string(k) + "]", n, &i)) return;
        pinned.push_back(i);
      }
    }
    for (const char* list : {"edges", "remove"}) {
      const YAML::Node e = node[list];
      if (!e) continue;
      if (!e.IsSequence()) {
        rd.Fail(e, std::string("graph.") + list, "expected a list of [i, j] pairs");
        return;
      }
      for (std::size_t k = 0; k < e.size(); ++k) {
        model::Edge pair;
        if (!rd.Pair(e[k], std::string("graph.") + list + "[" + std::to_string(k) + "]", n,
                     &pair)) {
          return;
        }
        if (pair.first == pair.second) {
          rd.Fail(e[k], std::string("graph.") + list + "[" + std::to_string(k) + "]",
                  "an edge needs two different robots");
          return;
        }
        (std::string(list) == "edges" ? extra : remove).push_back(pair);
      }
    }
    if (spec->topology == "custom" && extra.empty()) {
      rd.Fail(node, "graph.edges", "topology custom needs a non-empty edge list");
      return;
    }
  }
  if (rd.failed()) return;

  // expand the topology into directed edges {i, j}: j receives i
  std::vector<model::Edge> edges;
  const std::string& t = spec->topology;
  if (t == "complete" && static_cast<double>(n) * (n - 1) > kMaxEdges) {
    rd.FailAt(spec->graph_line > 0 ? spec->graph_line : spec->robots_line, "graph.topology",
              "a complete graph of " + std::to_string(n) + " robots has " +
                  std::to_string(static_cast<double>(n) * (n - 1)) + " edges, more than the " +
                  std::to_string(static_cast<long long>(kMaxEdges)) +
                  " allowed; use ring, path, star or custom for large teams");
    return;
  }
  if (t == "complete") {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j) edges.emplace_back(i, j);
      }
    }
  } else if (t == "ring") {
    for (int i = 0; i < n && n > 1; ++i) edges.emplace_back(i, (i + 1) % n);
  } else if (t == "path") {
    for (int i = 0; i + 1 < n; ++i) edges.emplace_back(i, i + 1);
  } else if (t == "star") {
    for (int j = 0; j < n; ++j) {
      if (j != center) edges.emplace_back(center, j);
    }
  }
  edges.insert(edges.end(), extra.begin(), extra.end());
  if (!spec->directed) {
    const std::size_t m = edges.size();
    for (std::size_t k = 0; k < m; ++k) edges.emplace_back(edges[k].second, edges[k].first);
  }
  std::set<model::Edge> removed(remove.begin(), remove.end());
  if (!spec->directed) {
    for (const auto& [i, j] : remove) removed.emplace(j, i);
  }
  std::erase_if(edges, [&](const model::Edge& e) { return removed.count(e) > 0; });
  spec->edges = std::move(edges);
  spec->pinned = std::move(pinned);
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
  if (node["isolate"]) rd.Bool(node["isolate"], "controller.isolate", &c->plugin_isolate);
  if (node["deadline"]) {
    if (!c->plugin_isolate) {
      rd.Fail(node["deadline"], "controller.deadline", "needs isolate: true");
      return;
    }
    if (rd.Positive(node["deadline"], "controller.deadline", &c->plugin_deadline_s) &&
        c->plugin_deadline_s > 3600.0) {
      rd.Fail(node["deadline"], "controller.deadline", "must be at most 3600 s");
    }
  }
}

void ReadController(Reader& rd, const YAML::Node& node, model::WorldSpec* spec) {
  model::ControllerSpec& c = spec->controller;
  if (!node) return;
  if (!rd.Keys(node, "controller", Allowed("controller"), {})) {
    return;
  }
  ReadIsolation(rd, node, &c);
  if (node["law"]) {
    spec->law_line = Reader::Line(node["law"]);
    rd.String(node["law"], "controller.law", &c.law);
  }
  if (node["plugin"]) {
    std::string path;
    spec->plugin_line = Reader::Line(node["plugin"]);
    if (!rd.String(node["plugin"], "controller.plugin", &path)) return;
    // a bare name (no '/') stays as written: the loader looks it up (control/plugin_controller.h)
    c.plugin_path = fs::path(path).is_absolute() || path.find('/') == std::string::npos
                        ? path
                        : (fs::path(spec->file).parent_path() / path).lexically_normal().string();
    c.law = "plugin";
    if (node["law"]) {
      rd.Fail(node["law"], "controller.law", "give either law or plugin, not both");
      return;
    }
  }
  if (const YAML::Node g = node["gain"]) {
    if (g.IsScalar() && g.Scalar() == "auto") {
      c.gain_auto = true;
    } else {
      if (rd.Positive(g, "controller.gain", &c.gain) && c.gain > kMaxGain) {
        rd.Fail(g, "controller.gain", "must be at most 1e9 (1/s), got " + g.Scalar());
      }
    }
  }
  if (const YAML::Node a = node["alpha_max"]) {
    const std::string s = a.IsScalar() ? a.Scalar() : "";
    if (s == "auto") {
      c.alpha_max_mode = model::ControllerSpec::AlphaMax::kAuto;
    } else if (s == "inf" || s == ".inf") {
      c.alpha_max_mode = model::ControllerSpec::AlphaMax::kInf;
    } else {
      c.alpha_max_mode = model::ControllerSpec::AlphaMax::kValue;
      if (a.IsScalar()) {
        double v = 0.0;
        if (YAML::convert<double>::decode(a, v) && std::isinf(v) && v > 0) {
          c.alpha_max_mode = model::ControllerSpec::AlphaMax::kInf;
          return;
        }
      }
      double v = 0.0;
      if (!a.IsScalar() || !YAML::convert<double>::decode(a, v) || !(v > 0.0)) {
        rd.Fail(a, "controller.alpha_max",
                "expected auto, inf or a positive number, got '" + Reader::Text(a) + "'");
        return;
      }
      c.alpha_max_value = v;
    }
  }
}

// one step of a dotted key: a map key or a list index
struct KeyStep {
  std::string name;
  long long index = -1;  ///< >= 0: a list index
};

// `graph.pinned`, `robots[2].x` -> steps; nullopt when malformed
std::optional<std::vector<KeyStep>> SplitKey(const std::string& key) {
  std::vector<KeyStep> steps;
  std::size_t i = 0;
  while (i < key.size()) {
    if (key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos || close == i + 1 || steps.empty()) return std::nullopt;
      const std::string digits = key.substr(i + 1, close - i - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) {
        return std::nullopt;
      }
      steps.push_back({"", std::stoll(digits)});
      i = close + 1;
      if (i < key.size() && key[i] != '.' && key[i] != '[') return std::nullopt;
      if (i < key.size() && key[i] == '.') ++i;
      continue;
    }
    const std::size_t end = key.find_first_of(".[", i);
    const std::string name = key.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (name.empty()) return std::nullopt;
    steps.push_back({name, -1});
    i = end == std::string::npos ? key.size() : end;
    if (i < key.size() && key[i] == '.') {
      ++i;
      if (i == key.size()) return std::nullopt;
    }
  }
  if (steps.empty()) return std::nullopt;
  return steps;
}

std::string Describe(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "a single value";
}

// sets (or erases) one dotted key in the YAML tree; maps on the way are created when missing
core::Status ApplyOverride(YAML::Node root, const model::WorldOverride& o) {
  const auto fail = [&](const std::string& msg) -> core::Status {
    return model::Relocate(BadInput("", 0, o.key, msg), {o});
  };
  const auto steps = SplitKey(o.key);
  if (!steps)
    return fail(
        "not a key path (expected names joined by '.', such as graph.topology or robots[2].x)");
  YAML::Node value;
  if (!o.erase) {
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      return fail("the value is not valid YAML: " + e.msg);
    }
  }
  YAML::Node cur = root;
  std::string walked;
  for (std::size_t k = 0; k < steps->size(); ++k) {
    const KeyStep& step = (*steps)[k];
    const bool last = k + 1 == steps->size();
    YAML::Node next;
    if (step.index >= 0) {
      if (!cur.IsSequence()) {
        return fail(walked + " is " + Describe(cur) + " in the world, not a list");
      }
      if (static_cast<std::size_t>(step.index) >= cur.size()) {
        return fail("index " + std::to_string(step.index) + " is past the end of " + walked + " (" +
                    std::to_string(cur.size()) + " items)");
      }
      walked += "[" + std::to_string(step.index) + "]";
      if (last && o.erase) return cur.remove(static_cast<std::size_t>(step.index)), core::Ok{};
      if (last) {
        cur[static_cast<std::size_t>(step.index)] = value;
        return core::Ok{};
      }
      next.reset(cur[static_cast<std::size_t>(step.index)]);
    } else {
      if (cur.IsSequence() || cur.IsScalar()) {
        return fail(walked + " is " + Describe(cur) + " in the world, so it has no key '" +
                    step.name + "'; set " + walked + " as a whole");
      }
      walked += (walked.empty() ? "" : ".") + step.name;
      // erasing what is not there is done already (and must not create the maps on the way)
      if (o.erase && (!cur.IsMap() || !static_cast<const YAML::Node&>(cur)[step.name])) {
        return core::Ok{};
      }
      if (last && o.erase) return cur.remove(step.name), core::Ok{};
      if (last) {
        cur[step.name] = value;
        return core::Ok{};
      }
      next.reset(cur[step.name]);
    }
    cur.reset(next);
  }
  return core::Ok{};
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

core::Result<model::WorldSpec> ReadWorldTree(const YAML::Node& root, const std::string& source,
                                             const std::string& file) {
  Reader rd(file);
  model::WorldSpec spec;
  spec.file = file;
  spec.source_text = source;
  if (!root.IsMap()) return BadInput(file, 1, "", "a world file must be a YAML map of keys");
  if (!rd.Keys(root, "", Allowed(""), Required(""))) {
    return rd.error();
  }

  spec.name = fs::path(file).stem().string();
  if (root["name"] && rd.String(root["name"], "name", &spec.name)) {
    // the name becomes a folder under runs/: it must not climb out of it
    if (spec.name.find('/') != std::string::npos || spec.name.find('\\') != std::string::npos ||
        spec.name == "." || spec.name == "..") {
      rd.Fail(root["name"], "name",
              "'" + spec.name + "' is used as a folder name: no '/', '\\', '.' or '..'");
    } else if (HasControlCharacter(spec.name)) {
      rd.Fail(
          root["name"], "name",
          "holds a control character (a newline, a tab, an escape); a name is one line of text");
    }
  }
  {
    std::string robot;
    spec.robot_line = Reader::Line(root["robot"]);
    if (rd.String(root["robot"], "robot", &robot)) {
      spec.robot_urdf_as_written = robot;
      spec.robot_urdf = fs::path(robot).is_absolute()
                            ? robot
                            : (fs::path(file).parent_path() / robot).lexically_normal().string();
    }
  }
  if (const YAML::Node w = root["wheels"]) {
    if (rd.Keys(w, "wheels", Allowed("wheels"), {})) {
      if (w["left_joint"]) rd.String(w["left_joint"], "wheels.left_joint", &spec.left_joint);
      if (w["right_joint"]) rd.String(w["right_joint"], "wheels.right_joint", &spec.right_joint);
    }
  }
  rd.Positive(root["tau_max"], "tau_max", &spec.tau_max_Nm);
  rd.Positive(root["duration"], "duration", &spec.duration_s);
  rd.Positive(root["dt"], "dt", &spec.dt_s);
  if (!rd.failed() && spec.dt_s > spec.duration_s) {
    rd.Fail(root["dt"], "dt",
            "dt (" + root["dt"].Scalar() + " s) is longer than duration (" +
                root["duration"].Scalar() + " s)");
  }
  if (!rd.failed() && spec.duration_s / spec.dt_s > kMaxTicks) {
    rd.Fail(root["dt"], "dt",
            "duration / dt is " + std::to_string(spec.duration_s / spec.dt_s) + " ticks; at most " +
                std::to_string(static_cast<long long>(kMaxTicks)) +
                " are allowed (use a longer dt or a shorter duration)");
  }
  if (!rd.failed()) {
    if (auto st = CheckWholeTicks(spec.duration_s, spec.dt_s, file, Reader::Line(root["duration"]),
                                  "duration");
        !st) {
      return st.error();
    }
  }
  if (const YAML::Node le = root["log_every"]) {
    rd.IntegerIn(le, "log_every", 1, 1000000000, &spec.log_every);
  }
  if (!rd.failed()) ReadReference(rd, root["reference"], &spec);
  spec.robots_line = Reader::Line(root["robots"]);
  if (!rd.failed()) ReadRobots(rd, root["robots"], &spec);
  if (!rd.failed()) ReadController(rd, root["controller"], &spec);
  if (!rd.failed()) ReadGraph(rd, root["graph"], &spec);
  if (const YAML::Node nz = root["noise"]; nz && !rd.failed()) {
    if (rd.Keys(nz, "noise", Allowed("noise"), {})) {
      if (nz["seed"]) {
        long long seed = 0;
        if (rd.Integer(nz["seed"], "noise.seed", &seed)) {
          if (seed < 0) rd.Fail(nz["seed"], "noise.seed", "must not be negative");
          spec.noise.seed = static_cast<std::uint64_t>(seed);
        }
      }
      if (nz["speed_std"])
        rd.NonNegative(nz["speed_std"], "noise.speed_std", &spec.noise.speed_std_radps);
      if (nz["torque_std"])
        rd.NonNegative(nz["torque_std"], "noise.torque_std", &spec.noise.torque_std_Nm);
    }
  }
  if (const YAML::Node cv = root["convergence"]; cv && !rd.failed()) {
    if (rd.Keys(cv, "convergence", Allowed("convergence"), {}) && cv["tol"]) {
      if (rd.Positive(cv["tol"], "convergence.tol", &spec.tol) && spec.tol >= 1.0) {
        rd.Fail(cv["tol"], "convergence.tol", "must be below 1 (a fraction of the initial error)");
      }
    }
  }
  if (const YAML::Node md = root["model"]; md && !rd.failed()) {
    if (rd.Keys(md, "model", Allowed("model"), {}) && md["wheel_inertia"]) {
      rd.Bool(md["wheel_inertia"], "model.wheel_inertia", &spec.wheel_inertia);
    }
  }
  if (root["engine"] && !rd.failed()) {
    const std::vector<std::string> engines = {"ideal", "bullet"};
    if (rd.String(root["engine"], "engine", &spec.engine) &&
        std::find(engines.begin(), engines.end(), spec.engine) == engines.end()) {
      rd.Fail(root["engine"], "engine",
              "unknown engine '" + spec.engine + "'; engines: " + Join(engines) +
                  DidYouMean(spec.engine, engines));
    }
  }
  if (const YAML::Node g = root["ground"]; g && !rd.failed()) {
    if (rd.Keys(g, "ground", Allowed("ground"), {})) {
      if (g["friction"]) rd.NonNegative(g["friction"], "ground.friction", &spec.ground.friction);
      if (g["rolling_friction"]) {
        rd.NonNegative(g["rolling_friction"], "ground.rolling_friction",
                       &spec.ground.rolling_friction);
      }
      if (g["spinning_friction"]) {
        rd.NonNegative(g["spinning_friction"], "ground.spinning_friction",
                       &spec.ground.spinning_friction);
      }
      if (g["restitution"])
        rd.NonNegative(g["restitution"], "ground.restitution", &spec.ground.restitution);
    }
  }
  if (const YAML::Node bt = root["bullet"]; bt && !rd.failed()) {
    if (rd.Keys(bt, "bullet", Allowed("bullet"), {})) {
      if (bt["solver_iterations"]) {
        rd.IntegerIn(bt["solver_iterations"], "bullet.solver_iterations", 1, 10000,
                     &spec.bullet.solver_iterations);
      }
      if (bt["solver_tolerance"]) {
        rd.NonNegative(bt["solver_tolerance"], "bullet.solver_tolerance",
                       &spec.bullet.solver_tolerance_mps);
      }
      if (bt["substeps"])
        rd.IntegerIn(bt["substeps"], "bullet.substeps", 1, 1000, &spec.bullet.substeps);
      if (bt["contact_erp"])
        rd.Positive(bt["contact_erp"], "bullet.contact_erp", &spec.bullet.contact_erp);
      if (bt["max_joint_speed"]) {
        rd.Positive(bt["max_joint_speed"], "bullet.max_joint_speed",
                    &spec.bullet.max_joint_speed_radps);
      }
      if (bt["robot_friction"]) {
        rd.NonNegative(bt["robot_friction"], "bullet.robot_friction", &spec.bullet.robot_friction);
      }
      if (bt["refine_substeps"]) {
        rd.IntegerIn(bt["refine_substeps"], "bullet.refine_substeps", 0, 10000,
                     &spec.bullet.refine_substeps);
      }
    }
  }
  if (rd.failed()) return rd.error();
  return spec;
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
  if (!fs::is_regular_file(s.robot_urdf)) {
    return model::Relocate(
        BadInput(s.file, s.robot_line, "robot",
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
      d.line = s.robot_line;
    }
    return model::Relocate(d, s.overrides);
  }
  world.robot = std::move(robot.value());
  auto params = model::DeriveParams(world.robot);
  if (!params) return params.error();
  world.params = *params;
  world.params.wheel_inertia = s.wheel_inertia;
  if (auto st = CheckWorldScales(world); !st) return st.error();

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
        BadInput(s.file, s.graph_line, "graph",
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

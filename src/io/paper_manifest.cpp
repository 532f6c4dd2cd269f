#include "io/paper_manifest.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/text.h"
#include "io/run_folder.h"
#include "io/text_file.h"
#include "io/world_reader.h"
#include "io/yaml_document.h"

namespace tocsim::io {
namespace {

namespace fs = std::filesystem;
using core::BadInput;

int Line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// the manifest being read: its file name, for every diagnostic
struct Reader {
  std::string file;
  const PaperManifest* manifest = nullptr;

  core::Diagnostic Error(const YAML::Node& n, const std::string& key,
                         const std::string& what) const {
    return BadInput(file, Line(n), key, what);
  }

  // a map whose keys are all in `allowed` and which has every key of `required`
  core::Status Keys(const YAML::Node& n, const std::string& key,
                    const std::vector<std::string>& allowed,
                    const std::vector<std::string>& required) const {
    if (!n.IsMap()) return Error(n, key, "expected a map");
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        return Error(it->first, Join(key, k),
                     "unknown key" + core::DidYouMean(k, allowed) + "; allowed here: " + list);
      }
    }
    for (const std::string& r : required) {
      if (!n[r]) return Error(n, Join(key, r), "missing required key");
    }
    return core::Ok{};
  }

  core::Result<std::string> Text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) return Error(n, key, "expected text");
    return n.Scalar();
  }

  static std::string Join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }
};

const PaperSweep* FindSweep(const PaperManifest& m, const std::string& name) {
  return m.sweep(name);
}

// the sweep named `n`, or an error listing the manifest's sweeps
core::Result<const PaperSweep*> SweepNamed(const Reader& r, const YAML::Node& n,
                                           const std::string& key) {
  auto name = r.Text(n, key);
  if (!name) return name.error();
  if (const PaperSweep* s = FindSweep(*r.manifest, *name)) return s;
  std::vector<std::string> names;
  for (const PaperSweep& s : r.manifest->sweeps) names.push_back(s.spec.name);
  return r.Error(
      n, key,
      "no sweep named '" + *name + "'" + core::DidYouMean(*name, names) +
          " in sweeps: (a sweep's name is its name: key or its file name without .yaml)");
}

core::Result<const SweepAxis*> AxisNamed(const Reader& r, const PaperSweep& s, const YAML::Node& n,
                                         const std::string& key) {
  auto name = r.Text(n, key);
  if (!name) return name.error();
  std::vector<std::string> names;
  for (const SweepAxis& a : s.spec.axes) {
    if (a.key == *name) return &a;
    names.push_back(a.key);
  }
  return r.Error(
      n, key,
      "'" + *name + "' is not an axis of sweep " + s.spec.name + core::DidYouMean(*name, names));
}

// `where: {law: timeopt, world: fig6-8}`: each key an axis, each value one of its values (or,
// on a world axis, a world's name)
core::Result<PaperWhere> ReadWhere(const Reader& r, const PaperSweep& s, const YAML::Node& n,
                                   const std::string& key) {
  if (!n.IsMap())
    return r.Error(n, key, "expected a map of axis names to values, such as {law: timeopt}");
  PaperWhere where;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = Reader::Join(key, it->first.Scalar());
    auto axis = AxisNamed(r, s, it->first, k);
    if (!axis) return axis.error();
    auto value = r.Text(it->second, k);
    if (!value) return value.error();
    std::vector<std::string> values = (*axis)->values;
    if ((*axis)->kind == SweepAxis::Kind::kWorld) {
      for (const auto& [file, name] : s.world_names) values.push_back(name);
    }
    if (std::find(values.begin(), values.end(), *value) == values.end()) {
      return r.Error(it->second, k,
                     "'" + *value + "' is not a value of axis " + (*axis)->key +
                         core::DidYouMean(*value, values));
    }
    where.emplace_back((*axis)->key, *value);
  }
  return where;
}

core::Result<std::string> ReadMetric(const Reader& r, const YAML::Node& n, const std::string& key) {
  auto m = r.Text(n, key);
  if (!m) return m.error();
  const auto& all = SummaryNumberPaths();
  if (std::find(all.begin(), all.end(), *m) == all.end()) {
    return r.Error(n, key,
                   "'" + *m + "' is not a number of summary.json" + core::DidYouMean(*m, all));
  }
  return *m;
}

// one conversion (%f, %e or %g with flags, width and precision) and any number of %%
bool FormatOk(const std::string& f) {
  static const std::regex kOne(R"(([^%]|%%)*%[-+ #0]*[0-9]*(\.[0-9]+)?[feg]([^%]|%%)*)");
  return std::regex_match(f, kOne);
}

bool CheckOk(const std::string& c) {
  static const std::regex kCheck(R"((<|<=|>|>=) *[-+]?[0-9.]+([eE][-+]?[0-9]+)?)");
  return std::regex_match(c, kCheck);
}

const std::vector<std::string> kCellKeys = {"metric", "stat",   "where", "over", "per",
                                            "scale",  "format", "none",  "check"};
const std::vector<std::string> kStats = {"value", "mean", "ci",    "min",
                                         "max",   "sum",  "count", "converged"};

core::Status ReadCellOptions(const Reader& r, const YAML::Node& n, const std::string& key,
                             PaperCell* c) {
  if (const YAML::Node f = n["format"]) {
    auto t = r.Text(f, key + ".format");
    if (!t) return t.error();
    if (!FormatOk(*t))
      return r.Error(f, key + ".format",
                     "expected a printf format with one %f, %e or %g, such as \"%.3f s\"");
    c->format = *t;
  }
  if (const YAML::Node f = n["none"]) {
    auto t = r.Text(f, key + ".none");
    if (!t) return t.error();
    c->none = *t;
  }
  if (const YAML::Node f = n["check"]) {
    auto t = r.Text(f, key + ".check");
    if (!t) return t.error();
    if (!CheckOk(*t))
      return r.Error(f, key + ".check", "expected a comparison such as \"< 2\" or \">= 1\"");
    c->check = *t;
  }
  if (const YAML::Node f = n["scale"]) {
    if (!f.IsScalar() || !YAML::convert<double>::decode(f, c->scale) || !std::isfinite(c->scale)) {
      return r.Error(f, key + ".scale", "expected a number");
    }
  }
  return core::Ok{};
}

// a cell's keys, in a map that may hold `extra` keys of its own (head, what, paper)
core::Result<PaperCell> ReadCell(const Reader& r, const PaperSweep& s, const YAML::Node& n,
                                 const std::string& key, const std::vector<std::string>& extra) {
  std::vector<std::string> allowed = kCellKeys;
  allowed.insert(allowed.end(), extra.begin(), extra.end());
  if (auto k = r.Keys(n, key, allowed, {}); !k) return k.error();
  PaperCell c;
  c.line = Line(n);
  if (const YAML::Node f = n["stat"]) {
    auto t = r.Text(f, key + ".stat");
    if (!t) return t.error();
    if (std::find(kStats.begin(), kStats.end(), *t) == kStats.end()) {
      return r.Error(f, key + ".stat",
                     "unknown statistic '" + *t + "'" + core::DidYouMean(*t, kStats) +
                         "; one of value, mean, ci, min, max, sum, count, converged");
    }
    c.stat = *t;
  }
  const bool counts = c.stat == "count" || c.stat == "converged";
  if (!n["metric"] && !counts) return r.Error(n, key + ".metric", "missing required key");
  for (const char* k : {"metric", "per"}) {
    if (!n[k]) continue;
    auto m = ReadMetric(r, n[k], key + "." + k);
    if (!m) return m.error();
    (std::string(k) == "metric" ? c.metric : c.per) = *m;
  }
  if (n["where"]) {
    auto w = ReadWhere(r, s, n["where"], key + ".where");
    if (!w) return w.error();
    c.where = *w;
  }
  if (n["over"]) {
    auto w = ReadWhere(r, s, n["over"], key + ".over");
    if (!w) return w.error();
    c.over = *w;
  }
  if (auto o = ReadCellOptions(r, n, key, &c); !o) return o.error();
  return c;
}

core::Result<std::vector<std::string>> ReadRowAxes(const Reader& r, const PaperSweep& s,
                                                   const YAML::Node& n, const std::string& key) {
  if (!n.IsSequence() || n.size() == 0)
    return r.Error(n, key, "expected a non-empty list of axis names, such as [world, law]");
  std::vector<std::string> rows;
  for (std::size_t k = 0; k < n.size(); ++k) {
    auto a = AxisNamed(r, s, n[k], key + "[" + std::to_string(k) + "]");
    if (!a) return a.error();
    rows.push_back((*a)->key);
  }
  return rows;
}

core::Result<PaperTable> ReadTable(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (auto k = r.Keys(n, key, {"sweep", "where", "rows", "columns"}, {"sweep", "rows", "columns"});
      !k)
    return k.error();
  PaperTable t;
  t.line = Line(n);
  auto s = SweepNamed(r, n["sweep"], key + ".sweep");
  if (!s) return s.error();
  t.sweep = (*s)->spec.name;
  if (n["where"]) {
    auto w = ReadWhere(r, **s, n["where"], key + ".where");
    if (!w) return w.error();
    t.where = *w;
  }
  auto rows = ReadRowAxes(r, **s, n["rows"], key + ".rows");
  if (!rows) return rows.error();
  t.rows = *rows;
  const YAML::Node cols = n["columns"];
  if (!cols.IsSequence() || cols.size() == 0)
    return r.Error(cols, key + ".columns", "expected a non-empty list of columns");
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const std::string ck = key + ".columns[" + std::to_string(k) + "]";
    auto c = ReadCell(r, **s, cols[k], ck, {"head"});
    if (!c) return c.error();
    if (!cols[k]["head"]) return r.Error(cols[k], ck + ".head", "missing required key");
    auto head = r.Text(cols[k]["head"], ck + ".head");
    if (!head) return head.error();
    t.columns.emplace_back(*head, *c);
  }
  return t;
}

core::Result<PaperClaim> ReadClaim(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (auto k = r.Keys(n, key, {"figure", "claim", "paper", "sweep", "measures", "note"},
                      {"figure", "claim", "paper", "sweep", "measures"});
      !k) {
    return k.error();
  }
  PaperClaim c;
  c.line = Line(n);
  auto s = SweepNamed(r, n["sweep"], key + ".sweep");
  if (!s) return s.error();
  c.sweep = (*s)->spec.name;
  for (auto [field, name] : {std::pair{&c.figure, "figure"},
                             {&c.claim, "claim"},
                             {&c.paper, "paper"},
                             {&c.note, "note"}}) {
    if (!n[name]) continue;
    auto t = r.Text(n[name], key + "." + name);
    if (!t) return t.error();
    *field = *t;
  }
  const YAML::Node ms = n["measures"];
  if (!ms.IsSequence() || ms.size() == 0)
    return r.Error(ms, key + ".measures", "expected a non-empty list of measures");
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const std::string mk = key + ".measures[" + std::to_string(k) + "]";
    auto cell = ReadCell(r, **s, ms[k], mk, {"what", "paper"});
    if (!cell) return cell.error();
    if (!ms[k]["what"]) return r.Error(ms[k], mk + ".what", "missing required key");
    PaperClaim::Measure m;
    m.cell = *cell;
    m.what = ms[k]["what"].Scalar();
    if (ms[k]["paper"]) m.paper = ms[k]["paper"].Scalar();
    c.measures.push_back(std::move(m));
  }
  return c;
}

core::Result<PaperOverlay> ReadOverlay(const Reader& r, const YAML::Node& n,
                                       const std::string& key) {
  if (auto k = r.Keys(n, key, {"name", "sweep", "by", "where", "t_max"}, {"name", "sweep", "by"});
      !k)
    return k.error();
  PaperOverlay o;
  o.line = Line(n);
  auto s = SweepNamed(r, n["sweep"], key + ".sweep");
  if (!s) return s.error();
  o.sweep = (*s)->spec.name;
  o.name = n["name"].Scalar();
  if (o.name.empty() || o.name.find_first_of("/\\") != std::string::npos || o.name[0] == '.') {
    return r.Error(n["name"], key + ".name", "expected a name usable as a folder");
  }
  auto by = AxisNamed(r, **s, n["by"], key + ".by");
  if (!by) return by.error();
  o.by = (*by)->key;
  if (n["where"]) {
    auto w = ReadWhere(r, **s, n["where"], key + ".where");
    if (!w) return w.error();
    o.where = *w;
  }
  if (const YAML::Node t = n["t_max"]) {
    double v = 0;
    if (!t.IsScalar() || !YAML::convert<double>::decode(t, v) || !(v > 0))
      return r.Error(t, key + ".t_max", "expected a time > 0 (s)");
    o.t_max_s = v;
  }
  return o;
}

core::Result<PaperBars> ReadBars(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (auto k = r.Keys(
          n, key, {"file", "sweep", "title", "x_label", "group_by", "groups", "series", "where"},
          {"file", "sweep", "title", "x_label", "group_by", "groups", "series"});
      !k) {
    return k.error();
  }
  PaperBars b;
  b.line = Line(n);
  auto s = SweepNamed(r, n["sweep"], key + ".sweep");
  if (!s) return s.error();
  b.sweep = (*s)->spec.name;
  b.file = n["file"].Scalar();
  if (fs::path(b.file).extension() != ".png" || b.file.find("..") != std::string::npos ||
      fs::path(b.file).is_absolute()) {
    return r.Error(n["file"], key + ".file", "expected a .png file name inside the output folder");
  }
  b.title = n["title"].Scalar();
  b.x_label = n["x_label"].Scalar();
  for (auto [field, name] : {std::pair{&b.group_by, "group_by"}, {&b.series, "series"}}) {
    auto a = AxisNamed(r, **s, n[name], key + "." + name);
    if (!a) return a.error();
    *field = (*a)->key;
  }
  if (n["where"]) {
    auto w = ReadWhere(r, **s, n["where"], key + ".where");
    if (!w) return w.error();
    b.where = *w;
  }
  const YAML::Node g = n["groups"];
  if (!g.IsMap() || g.size() == 0)
    return r.Error(g, key + ".groups", "expected a map of group_by values to labels");
  YAML::Node as_where(YAML::NodeType::Map);
  for (auto it = g.begin(); it != g.end(); ++it) {
    YAML::Node one;
    one[b.group_by] = it->first;
    if (auto w = ReadWhere(r, **s, one, key + ".groups"); !w)
      return r.Error(it->first, key + ".groups." + it->first.Scalar(), w.error().message);
    b.groups.emplace_back(it->first.Scalar(), it->second.Scalar());
  }
  return b;
}

core::Result<PaperSection> ReadPlots(const Reader& r, const YAML::Node& n, const std::string& key) {
  if (auto k = r.Keys(n, key, {"overlay", "bars"}, {}); !k) return k.error();
  PaperSection sec;
  sec.kind = PaperSection::Kind::kPlots;
  for (const char* kind : {"overlay", "bars"}) {
    const YAML::Node list = n[kind];
    if (!list) continue;
    if (!list.IsSequence()) return r.Error(list, key + "." + kind, "expected a list");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string ik = key + "." + kind + "[" + std::to_string(k) + "]";
      if (std::string(kind) == "overlay") {
        auto o = ReadOverlay(r, list[k], ik);
        if (!o) return o.error();
        sec.overlays.push_back(*o);
      } else {
        auto b = ReadBars(r, list[k], ik);
        if (!b) return b.error();
        sec.bars.push_back(*b);
      }
    }
  }
  return sec;
}

// `{metric}` and `{extend.max_duration}` placeholders of a text section
core::Status CheckPlaceholders(const Reader& r, const YAML::Node& n, const std::string& key) {
  static const std::regex kPlaceholder(R"(\{([a-z_.]+)\})");
  const std::string text = n.Scalar();
  std::vector<std::string> known = SummaryNumberPaths();
  known.insert(known.end(), {"extend.factor", "extend.max_duration"});
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kPlaceholder);
       it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      return r.Error(
          n, key,
          "unknown placeholder {" + name + "}" + core::DidYouMean(name, known) +
              "; a placeholder is a number of summary.json or extend.factor, extend.max_duration");
    }
  }
  return core::Ok{};
}

core::Result<PaperSection> ReadSection(const Reader& r, const YAML::Node& n,
                                       const std::string& key) {
  if (auto k = r.Keys(n, key, {"text", "table", "claim", "plots"}, {}); !k) return k.error();
  if (n.size() != 1) return r.Error(n, key, "a section is one of text, table, claim, plots");
  PaperSection sec;
  const std::string kind = n.begin()->first.Scalar();
  const YAML::Node body = n.begin()->second;
  if (kind == "text") {
    auto t = r.Text(body, key + ".text");
    if (!t) return t.error();
    if (auto p = CheckPlaceholders(r, body, key + ".text"); !p) return p.error();
    sec.text = *t;
  } else if (kind == "table") {
    auto t = ReadTable(r, body, key + ".table");
    if (!t) return t.error();
    sec.kind = PaperSection::Kind::kTable;
    sec.table = *t;
  } else if (kind == "claim") {
    auto c = ReadClaim(r, body, key + ".claim");
    if (!c) return c.error();
    sec.kind = PaperSection::Kind::kClaim;
    sec.claim = *c;
  } else {
    auto p = ReadPlots(r, body, key + ".plots");
    if (!p) return p.error();
    sec = *p;
  }
  sec.line = Line(n);
  return sec;
}

// `sweeps: [laws.sweep.yaml, ...]`, each read and named; world axes learn their worlds' names
core::Result<std::vector<PaperSweep>> ReadSweeps(const Reader& r, const YAML::Node& n) {
  if (!n.IsSequence() || n.size() == 0)
    return r.Error(n, "sweeps", "expected a non-empty list of sweep files");
  std::vector<PaperSweep> sweeps;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string key = "sweeps[" + std::to_string(k) + "]";
    auto f = r.Text(n[k], key);
    if (!f) return f.error();
    PaperSweep s;
    s.file = fs::path(*f).is_absolute()
                 ? *f
                 : (fs::path(r.file).parent_path() / *f).lexically_normal().string();
    if (!IsRegularFile(s.file))
      return r.Error(n[k], key,
                     "the sweep file '" + *f + "' does not exist (looked for " + s.file + ")");
    auto spec = ReadSweepFile(s.file);
    if (!spec) return spec.error();
    s.spec = *spec;
    for (const PaperSweep& other : sweeps) {
      if (other.spec.name == s.spec.name)
        return r.Error(n[k], key, "two sweeps are named '" + s.spec.name + "'");
    }
    for (const SweepAxis& a : s.spec.axes) {
      for (std::size_t v = 0; a.kind == SweepAxis::Kind::kWorld && v < a.values.size(); ++v) {
        auto w = ReadWorldSpecFile(a.paths[v]);
        if (!w) return w.error();
        s.world_names.emplace_back(a.values[v], w->name);
      }
    }
    if (s.world_names.empty()) {
      auto w = ReadWorldSpecFile(s.spec.world);
      if (!w) return w.error();
      s.world_names.emplace_back("", w->name);
    }
    sweeps.push_back(std::move(s));
  }
  return sweeps;
}

core::Result<PaperManifest> Parse(const YAML::Node& root, const std::string& file) {
  PaperManifest m;
  m.file = file;
  Reader r{file, &m};
  if (auto k = r.Keys(root, "", {"title", "sweeps", "facts", "sections"},
                      {"title", "sweeps", "sections"});
      !k)
    return k.error();
  m.title = root["title"].Scalar();
  auto sweeps = ReadSweeps(r, root["sweeps"]);
  if (!sweeps) return sweeps.error();
  m.sweeps = std::move(*sweeps);
  m.facts = m.sweeps.front().spec.name;
  if (root["facts"]) {
    auto s = SweepNamed(r, root["facts"], "facts");
    if (!s) return s.error();
    m.facts = (*s)->spec.name;
  }
  const YAML::Node secs = root["sections"];
  if (!secs.IsSequence() || secs.size() == 0)
    return r.Error(secs, "sections", "expected a non-empty list of sections");
  for (std::size_t k = 0; k < secs.size(); ++k) {
    auto s = ReadSection(r, secs[k], "sections[" + std::to_string(k) + "]");
    if (!s) return s.error();
    m.sections.push_back(std::move(*s));
  }
  return m;
}

}  // namespace

const PaperSweep* PaperManifest::sweep(const std::string& name) const {
  for (const PaperSweep& s : sweeps) {
    if (s.spec.name == name) return &s;
  }
  return nullptr;
}

core::Result<PaperManifest> ReadPaperManifest(const std::string& path) {
  auto text = ReadInputFile(path, path, "paper manifest");
  if (!text) return text.error();
  auto root_or = LoadSingleYamlDocument(*text, path);
  if (!root_or) return root_or.error();
  const YAML::Node root = *root_or;
  if (!root.IsMap())
    return BadInput(path, 1, "",
                    "a paper manifest is a YAML map with title:, sweeps: and sections:");
  return Parse(root, path);
}

}  // namespace tocsim::io

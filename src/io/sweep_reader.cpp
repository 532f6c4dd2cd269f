#include "io/sweep_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/text.h"
#include "io/text_file.h"
#include "io/yaml_document.h"

namespace tocsim::io {
namespace {

namespace fs = std::filesystem;
using core::BadInput;

int Line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// a value as YAML text that reads back as the same node: a scalar as written, lists and maps in
// flow style
std::string ValueText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

core::Result<std::vector<std::uint64_t>> ReadSeeds(const YAML::Node& n, const std::string& file) {
  std::vector<std::uint64_t> seeds;
  const auto integer = [&](const YAML::Node& v, const std::string& key,
                           long long lo) -> core::Result<long long> {
    long long x = 0;
    if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x)) {
      return BadInput(file, Line(v), key,
                      "expected an integer, got '" +
                          (v.IsScalar() ? v.Scalar() : std::string("a list or map")) + "'");
    }
    if (x < lo)
      return BadInput(file, Line(v), key,
                      "must be at least " + std::to_string(lo) + ", got " + v.Scalar());
    return x;
  };
  if (n.IsSequence()) {
    if (n.size() == 0) return BadInput(file, Line(n), "seeds", "an empty seed list gives no runs");
    for (std::size_t k = 0; k < n.size(); ++k) {
      auto s = integer(n[k], "seeds[" + std::to_string(k) + "]", 0);
      if (!s) return s.error();
      if (std::find(seeds.begin(), seeds.end(), static_cast<std::uint64_t>(*s)) != seeds.end()) {
        // the same seed twice is the same run twice, counted as two independent samples
        return BadInput(file, Line(n[k]), "seeds[" + std::to_string(k) + "]",
                        "seed " + n[k].Scalar() +
                            " is listed twice (a repeated seed repeats the same run, which the "
                            "confidence interval would count as an independent sample)");
      }
      seeds.push_back(static_cast<std::uint64_t>(*s));
    }
    return seeds;
  }
  auto count = integer(n, "seeds", 1);
  if (!count) return count.error();
  if (static_cast<std::uint64_t>(*count) > kMaxSweepRuns) {
    return BadInput(
        file, Line(n), "seeds",
        "more seeds than the " + std::to_string(kMaxSweepRuns) + " runs a sweep may have");
  }
  for (long long s = 1; s <= *count; ++s) seeds.push_back(static_cast<std::uint64_t>(s));
  return seeds;
}

// `name: {controller.law: consensus, controller.gain: auto}` entries of a variant axis
core::Result<SweepAxis> ReadVariants(SweepAxis axis, const YAML::Node& variants,
                                     const std::string& file) {
  axis.kind = SweepAxis::Kind::kVariants;
  const std::string key = "axes." + axis.key;
  if (variants.size() == 0)
    return BadInput(file, Line(variants), key, "an empty axis gives no runs");
  for (auto it = variants.begin(); it != variants.end(); ++it) {
    const std::string name = it->first.IsScalar() ? it->first.Scalar() : "";
    const std::string where = key + "." + name;
    if (name.empty()) return BadInput(file, Line(it->first), key, "a variant needs a name");
    if (std::find(axis.values.begin(), axis.values.end(), name) != axis.values.end()) {
      return BadInput(file, Line(it->first), where, "duplicate variant");
    }
    const YAML::Node keys = it->second;
    if (!keys.IsMap() || keys.size() == 0) {
      return BadInput(
          file, Line(keys), where,
          "expected a map of the world keys this variant sets, such as {controller.law: consensus, "
          "controller.gain: auto}");
    }
    std::vector<SweepSetting> settings;
    for (auto k = keys.begin(); k != keys.end(); ++k) {
      settings.push_back({k->first.Scalar(), ValueText(k->second), Line(k->first)});
    }
    axis.values.push_back(name);
    axis.lines.push_back(Line(it->first));
    axis.settings.push_back(std::move(settings));
  }
  return axis;
}

core::Result<std::vector<SweepAxis>> ReadAxes(const YAML::Node& n, const std::string& file) {
  if (!n.IsMap() || n.size() == 0) {
    return BadInput(
        file, Line(n), "axes",
        "expected a map of world keys to lists of values, such as tau_max: [0.02, 0.05]");
  }
  std::vector<SweepAxis> axes;
  for (auto it = n.begin(); it != n.end(); ++it) {
    SweepAxis axis;
    axis.key = it->first.Scalar();
    const std::string key = "axes." + axis.key;
    if (std::any_of(axes.begin(), axes.end(),
                    [&](const SweepAxis& a) { return a.key == axis.key; })) {
      return BadInput(file, Line(it->first), key, "duplicate axis");
    }
    const YAML::Node values = it->second;
    if (values.IsMap()) {
      auto variants = ReadVariants(std::move(axis), values, file);
      if (!variants) return variants.error();
      axes.push_back(std::move(*variants));
      continue;
    }
    if (!values.IsSequence()) {
      return BadInput(
          file, Line(values), key,
          "expected a list of values, such as [0.02, 0.05], or a map of named variants");
    }
    if (values.size() == 0) return BadInput(file, Line(values), key, "an empty axis gives no runs");
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (std::find(axis.values.begin(), axis.values.end(), ValueText(values[k])) !=
          axis.values.end()) {
        return BadInput(file, Line(values[k]), key + "[" + std::to_string(k) + "]",
                        "the value " + ValueText(values[k]) + " is listed twice");
      }
      axis.values.push_back(ValueText(values[k]));
      axis.lines.push_back(Line(values[k]));
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

// `world:` a file, or a list of files (the axis `world`), each resolved against the sweep's folder
core::Result<SweepAxis> ReadWorlds(const YAML::Node& n, const std::string& file) {
  SweepAxis axis;
  axis.key = "world";
  axis.kind = SweepAxis::Kind::kWorld;
  const bool list = n.IsSequence();
  if (list && n.size() == 0)
    return BadInput(file, Line(n), "world", "an empty world list gives no runs");
  for (std::size_t k = 0; k < (list ? n.size() : 1); ++k) {
    const YAML::Node w = list ? n[k] : n;
    const std::string key = list ? "world[" + std::to_string(k) + "]" : "world";
    if (!w.IsScalar() || w.Scalar().empty()) {
      return BadInput(file, Line(w), key,
                      "expected the path of a base world file (or a list of them)");
    }
    const std::string path =
        fs::path(w.Scalar()).is_absolute()
            ? w.Scalar()
            : (fs::path(file).parent_path() / w.Scalar()).lexically_normal().string();
    if (!IsRegularFile(path)) {
      return BadInput(file, Line(w), key,
                      "the world '" + w.Scalar() +
                          "' does not exist or is not a file (looked for " + path + ")");
    }
    if (std::find(axis.values.begin(), axis.values.end(), w.Scalar()) != axis.values.end()) {
      return BadInput(file, Line(w), key, "duplicate world");
    }
    axis.values.push_back(w.Scalar());
    axis.lines.push_back(Line(w));
    axis.paths.push_back(path);
  }
  return axis;
}

core::Result<SweepExtend> ReadExtend(const YAML::Node& n, const std::string& file) {
  if (!n.IsMap())
    return BadInput(file, Line(n), "extend", "expected {factor: 4, max_duration: 120}");
  SweepExtend e;
  e.line = Line(n);
  const std::vector<std::string> allowed = {"factor", "max_duration"};
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      return BadInput(
          file, Line(it->first), "extend." + key,
          "unknown key" + core::DidYouMean(key, allowed) + "; extend has factor, max_duration");
    }
  }
  for (const std::string& key : allowed) {
    const YAML::Node v = n[key];
    double x = 0.0;
    if (!v) return BadInput(file, e.line, "extend." + key, "missing required key");
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !std::isfinite(x)) {
      return BadInput(file, Line(v), "extend." + key,
                      "expected a number, got '" +
                          (v.IsScalar() ? v.Scalar() : std::string("a list or map")) + "'");
    }
    if (key == "factor" && !(x > 1.0))
      return BadInput(file, Line(v), "extend.factor", "must be > 1, got " + v.Scalar());
    if (key == "max_duration" && !(x > 0.0))
      return BadInput(file, Line(v), "extend.max_duration", "must be > 0 s, got " + v.Scalar());
    (key == "factor" ? e.factor : e.max_duration_s) = x;
  }
  return e;
}

// true when setting `a` and setting `b` touch the same world value: the same key, or one inside
// the other (`graph` holds `graph.topology`, `robots` holds `robots[2].x`)
bool KeysOverlap(const std::string& a, const std::string& b) {
  const auto inside = [](const std::string& outer, const std::string& inner) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  return a == b || inside(a, b) || inside(b, a);
}

// one world key an axis (or the seeds) sets, where it is written
struct KeyUse {
  std::string key, where;  ///< the world key; the sweep key that sets it (axes.tau_max, seeds)
  std::size_t axis;        ///< index into spec.axes; axes.size() for the seeds
  std::size_t variant;     ///< kVariants: which variant; else 0
  int line;
};

std::vector<KeyUse> KeyUses(const SweepSpec& spec) {
  std::vector<KeyUse> uses;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const SweepAxis& axis = spec.axes[a];
    if (axis.kind == SweepAxis::Kind::kKey) {
      uses.push_back({axis.key, "axes." + axis.key, a, 0, axis.lines.front()});
    } else if (axis.kind == SweepAxis::Kind::kVariants) {
      for (std::size_t v = 0; v < axis.settings.size(); ++v) {
        for (const SweepSetting& s : axis.settings[v]) {
          uses.push_back({s.key, "axes." + axis.key + "." + axis.values[v], a, v, s.line});
        }
      }
    }
  }
  if (!spec.seeds.empty())
    uses.push_back({"noise.seed", "seeds", spec.axes.size(), 0, spec.seeds_line});
  return uses;
}

}  // namespace

core::Status CheckSweepKeys(const SweepSpec& spec) {
  const std::vector<KeyUse> uses = KeyUses(spec);
  for (std::size_t j = 0; j < uses.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      const KeyUse &a = uses[i], &b = uses[j];
      // two variants of one axis never run together; two keys of one variant, or of two axes, do
      const bool together = a.axis != b.axis || a.variant == b.variant;
      if (!together || !KeysOverlap(a.key, b.key)) continue;
      return BadInput(spec.file, b.line, b.where,
                      "sets '" + b.key + "', which " + a.where +
                          (a.line > 0 ? " (line " + std::to_string(a.line) + ")" : "") +
                          " sets too ('" + a.key +
                          "'): a run would use one of the two values and be labelled with "
                          "both; keep one");
    }
  }
  return core::Ok{};
}

namespace {

// what a sweep file could never have resolved to, or "": a resolved sweep is checked as hard as
// the sweep file it came from
std::string ResolvedSweepProblem(const SweepSpec& spec) {
  if (spec.name.empty() || spec.name.find_first_of("/\\") != std::string::npos ||
      spec.name == "." || spec.name == "..")
    return "name '" + spec.name + "'";
  if (spec.axes.empty() || spec.run_count() > kMaxSweepRuns) return "run count";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (spec.axes[a].key == spec.axes[b].key) return "axis " + spec.axes[a].key + " twice";
    }
    if ((spec.axes[a].kind == SweepAxis::Kind::kWorld) != (a == 0 && spec.axes[a].key == "world"))
      return "axis " + spec.axes[a].key;
    const std::vector<std::string>& v = spec.axes[a].values;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (std::find(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v[k]) !=
          v.begin() + static_cast<std::ptrdiff_t>(k))
        return "axis " + spec.axes[a].key + " lists " + v[k] + " twice";
    }
  }
  for (std::size_t k = 0; k < spec.seeds.size(); ++k) {
    if (std::find(spec.seeds.begin(), spec.seeds.begin() + static_cast<std::ptrdiff_t>(k),
                  spec.seeds[k]) != spec.seeds.begin() + static_cast<std::ptrdiff_t>(k))
      return "seed " + std::to_string(spec.seeds[k]) + " twice";
  }
  const SweepExtend& e = spec.extend;
  if (e.factor != 0.0 && !(std::isfinite(e.factor) && e.factor > 1.0 &&
                           std::isfinite(e.max_duration_s) && e.max_duration_s > 0.0))
    return "extend";
  if (auto s = CheckSweepKeys(spec); !s) return s.error().message;
  return "";
}

// one axis of DIR/sweep.json; throws on a malformed one (caught by ReadSweepJson)
SweepAxis AxisFromJson(const nlohmann::json& a) {
  SweepAxis axis;
  axis.key = a.at("key").get<std::string>();
  axis.values = a.at("values").get<std::vector<std::string>>();
  axis.lines = a.at("lines").get<std::vector<int>>();
  const std::string kind = a.value("kind", "key");
  if (kind == "variants") {
    axis.kind = SweepAxis::Kind::kVariants;
    for (const auto& variant : a.at("settings")) {
      std::vector<SweepSetting> keys;
      for (const auto& s : variant) {
        keys.push_back({s.at("key").get<std::string>(), s.at("value").get<std::string>(),
                        s.at("line").get<int>()});
      }
      axis.settings.push_back(std::move(keys));
    }
    if (axis.settings.size() != axis.values.size()) throw std::runtime_error("variant count");
  } else if (kind == "world") {
    axis.kind = SweepAxis::Kind::kWorld;
    axis.paths = a.at("paths").get<std::vector<std::string>>();
    if (axis.paths.size() != axis.values.size()) throw std::runtime_error("world count");
  } else if (kind != "key") {
    throw std::runtime_error("axis kind '" + kind + "'");
  }
  if (axis.values.empty() || axis.lines.size() != axis.values.size())
    throw std::runtime_error("axis " + axis.key);
  return axis;
}

}  // namespace

std::uint64_t SweepSpec::point_count() const {
  std::uint64_t n = 1;
  for (const SweepAxis& a : axes) n *= a.values.size();
  return n;
}

std::uint64_t SweepSpec::run_count() const { return point_count() * seeds_per_point(); }

core::Result<SweepSpec> ParseSweep(const std::string& yaml_text, const std::string& file) {
  // the text itself: UTF-8, one document, bounded nesting (io/text_file.h, io/yaml_document.h)
  if (auto s = CheckUtf8(yaml_text, file); !s) return s.error();
  auto root_or = LoadSingleYamlDocument(yaml_text, file);
  if (!root_or) return root_or.error();
  const YAML::Node root = *root_or;
  if (!root.IsMap())
    return BadInput(file, 1, "", "a sweep file must be a YAML map with world: and axes:");
  const std::vector<std::string> allowed = {"name", "world", "axes", "seeds", "extend", "keep"};
  std::vector<std::string> seen;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      return BadInput(file, Line(it->first), key,
                      "unknown key" + core::DidYouMean(key, allowed) +
                          "; a sweep file has name, world, axes, seeds, extend, keep");
    }
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      return BadInput(file, Line(it->first), key, "duplicate key (YAML keeps only one of them)");
    }
    seen.push_back(key);
  }
  SweepSpec spec;
  spec.file = file;
  for (const char* key : {"world", "axes"}) {
    if (!root[key]) return BadInput(file, 1, key, "missing required key");
  }
  auto worlds = ReadWorlds(root["world"], file);
  if (!worlds) return worlds.error();
  spec.world = worlds->paths.front();
  spec.name = fs::path(file).stem().string();
  if (const YAML::Node name = root["name"]) {
    const std::string n = name.IsScalar() ? name.Scalar() : "";
    if (n.size() > kMaxSweepNameBytes) {
      return BadInput(file, Line(name), "name",
                      "is " + std::to_string(n.size()) +
                          " bytes long; a sweep name names its "
                          "folder and its Slurm job, at most " +
                          std::to_string(kMaxSweepNameBytes) + " bytes");
    }
    if (n.empty() || n.find_first_of("/\\") != std::string::npos || n == "." || n == ".." ||
        std::any_of(n.begin(), n.end(), [](unsigned char c) { return c < 0x20; })) {
      return BadInput(
          file, Line(name), "name",
          "expected a name usable as a folder (no '/', '\\', '.', '..' or control characters)");
    }
    spec.name = n;
  }
  auto axes = ReadAxes(root["axes"], file);
  if (!axes) return axes.error();
  spec.axes = std::move(*axes);
  if (root["world"].IsSequence()) {
    // the worlds are the first axis, slowest of all
    for (const SweepAxis& a : spec.axes) {
      if (a.key == "world")
        return BadInput(file, a.lines.front(), "axes.world",
                        "the world list is the axis world already");
    }
    spec.axes.insert(spec.axes.begin(), std::move(*worlds));
  }
  if (const YAML::Node extend = root["extend"]) {
    auto e = ReadExtend(extend, file);
    if (!e) return e.error();
    spec.extend = *e;
  }
  if (const YAML::Node seeds = root["seeds"]) {
    auto s = ReadSeeds(seeds, file);
    if (!s) return s.error();
    spec.seeds = std::move(*s);
    spec.seeds_line = Line(seeds);
  }
  if (const YAML::Node keep = root["keep"]) {
    if (!keep.IsScalar() || (keep.Scalar() != "all" && keep.Scalar() != "summary")) {
      return BadInput(file, Line(keep), "keep",
                      "expected all (every run's trace) or summary (no traces), got '" +
                          (keep.IsScalar() ? keep.Scalar()
                                           : std::string("a ") + (keep.IsMap() ? "map" : "list")) +
                          "'");
    }
    spec.keep_traces = keep.Scalar() == "all";
  }
  if (auto s = CheckSweepKeys(spec); !s) return s.error();
  // the product, without overflowing on the way
  double runs = static_cast<double>(spec.seeds_per_point());
  std::string product = spec.seeds.empty() ? "" : std::to_string(spec.seeds.size()) + " seeds";
  for (const SweepAxis& a : spec.axes) {
    runs *= static_cast<double>(a.values.size());
    product = std::to_string(a.values.size()) + (product.empty() ? "" : " x ") + product;
  }
  if (runs > static_cast<double>(kMaxSweepRuns)) {
    return BadInput(file, Line(root["axes"]), "axes",
                    "the sweep has " + product + " = " +
                        std::to_string(static_cast<long long>(runs)) + " runs, more than the " +
                        std::to_string(kMaxSweepRuns) + " allowed; split it into several sweeps");
  }
  return spec;
}

core::Result<SweepSpec> ReadSweepFile(const std::string& path) {
  auto text = ReadInputFile(path, path, "sweep");
  if (!text) return text.error();
  return ParseSweep(*text, path);
}

SweepRun DecomposeRun(const SweepSpec& spec, std::uint64_t run) {
  SweepRun r;
  r.run = run;
  r.point = run / spec.seeds_per_point();
  r.seed_index = spec.seeds.empty() ? 0 : static_cast<std::size_t>(run % spec.seeds.size());
  r.value_index.resize(spec.axes.size());
  std::uint64_t rest = r.point;
  for (std::size_t a = spec.axes.size(); a-- > 0;) {
    r.value_index[a] = static_cast<std::size_t>(rest % spec.axes[a].values.size());
    rest /= spec.axes[a].values.size();
  }
  return r;
}

std::string WorldOf(const SweepSpec& spec, std::uint64_t run) {
  if (spec.axes.empty() || spec.axes.front().kind != SweepAxis::Kind::kWorld) return spec.world;
  return spec.axes.front().paths[DecomposeRun(spec, run).value_index.front()];
}

std::uint64_t AttemptCount(double duration_s, const SweepExtend& extend) {
  if (!extend.enabled() || !(duration_s > 0.0) || duration_s >= extend.max_duration_s) return 1;
  // d f^(k-1) < cap for the attempts before the last: 1 + ceil(log(cap / d) / log f), counted
  // without building the chain (a factor of 1 + 1e-16 would need ~1e16 of them)
  const double steps =
      std::ceil(std::log(extend.max_duration_s / duration_s) / std::log(extend.factor) - 1e-9);
  if (!(steps < 1e9)) return std::numeric_limits<std::uint64_t>::max();
  return 1 + static_cast<std::uint64_t>(std::max(1.0, steps));
}

std::vector<double> DurationChain(double duration_s, const SweepExtend& extend) {
  std::vector<double> chain = {duration_s};
  while (extend.enabled() && chain.back() < extend.max_duration_s &&
         chain.size() < kMaxExtendAttempts) {
    const double next = std::min(extend.max_duration_s, chain.back() * extend.factor);
    if (!(next > chain.back())) break;  // a factor lost in rounding
    chain.push_back(next);
  }
  return chain;
}

model::WorldOverrides PointOverrides(const SweepSpec& spec, std::uint64_t run) {
  const SweepRun r = DecomposeRun(spec, run);
  model::WorldOverrides out;
  const auto add = [&](const std::string& key, const std::string& value, int line,
                       const std::string& origin_key) {
    model::WorldOverride o(key, value);
    o.origin = spec.file;
    o.origin_line = line;
    o.origin_key = origin_key;
    o.world_key_in_message = true;
    out.push_back(std::move(o));
  };
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const SweepAxis& axis = spec.axes[a];
    const std::size_t k = r.value_index[a];
    switch (axis.kind) {
      case SweepAxis::Kind::kKey:
        add(axis.key, axis.values[k], axis.lines[k],
            "axes." + axis.key + "[" + std::to_string(k) + "]");
        break;
      case SweepAxis::Kind::kVariants:
        for (const SweepSetting& s : axis.settings[k])
          add(s.key, s.value, s.line, "axes." + axis.key + "." + axis.values[k]);
        break;
      case SweepAxis::Kind::kWorld:
        break;
    }
  }
  if (!spec.seeds.empty()) {
    add("noise.seed", std::to_string(spec.seeds[r.seed_index]), spec.seeds_line,
        "seeds[" + std::to_string(r.seed_index) + "]");
  }
  return out;
}

std::string SweepJson(const SweepSpec& spec) {
  nlohmann::ordered_json j;
  j["name"] = spec.name;
  j["sweep_file"] = fs::absolute(spec.file).lexically_normal().string();
  j["world"] = fs::absolute(spec.world).lexically_normal().string();
  j["runs"] = spec.run_count();
  nlohmann::ordered_json axes = nlohmann::ordered_json::array();
  for (const SweepAxis& a : spec.axes) {
    nlohmann::ordered_json axis = {{"key", a.key}, {"values", a.values}, {"lines", a.lines}};
    if (a.kind == SweepAxis::Kind::kVariants) {
      axis["kind"] = "variants";
      nlohmann::ordered_json settings = nlohmann::ordered_json::array();
      for (const auto& variant : a.settings) {
        nlohmann::ordered_json keys = nlohmann::ordered_json::array();
        for (const SweepSetting& s : variant)
          keys.push_back({{"key", s.key}, {"value", s.value}, {"line", s.line}});
        settings.push_back(std::move(keys));
      }
      axis["settings"] = std::move(settings);
    } else if (a.kind == SweepAxis::Kind::kWorld) {
      axis["kind"] = "world";
      std::vector<std::string> paths;
      for (const std::string& p : a.paths)
        paths.push_back(fs::absolute(p).lexically_normal().string());
      axis["paths"] = paths;
    }
    axes.push_back(std::move(axis));
  }
  j["axes"] = std::move(axes);
  if (spec.extend.enabled()) {
    j["extend"] = {{"factor", spec.extend.factor},
                   {"max_duration", spec.extend.max_duration_s},
                   {"line", spec.extend.line}};
  }
  j["seeds"] = spec.seeds;
  j["seeds_line"] = spec.seeds_line;
  // written only when not the default, so the sweep.json of a sweep without `keep` is as before
  if (!spec.keep_traces) j["keep"] = "summary";
  return j.dump(2) + "\n";
}

core::Result<SweepSpec> ReadSweepJson(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return BadInput(path.string(), 0, "",
                    "cannot read the resolved sweep (is " + path.parent_path().string() +
                        " a sweep folder made by `tocsim sweep`?)");
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    SweepSpec spec;
    spec.name = j.at("name").get<std::string>();
    spec.file = j.at("sweep_file").get<std::string>();
    spec.world = j.at("world").get<std::string>();
    for (const auto& a : j.at("axes")) spec.axes.push_back(AxisFromJson(a));
    if (j.contains("extend")) {
      const auto& e = j.at("extend");
      spec.extend = {e.at("factor").get<double>(), e.at("max_duration").get<double>(),
                     e.at("line").get<int>()};
    }
    for (const auto& seed : j.at("seeds")) {
      // a JSON -1 would read back as 2^64 - 1
      if (!seed.is_number_unsigned()) throw std::runtime_error("seed " + seed.dump());
      spec.seeds.push_back(seed.get<std::uint64_t>());
    }
    spec.seeds_line = j.at("seeds_line").get<int>();
    if (j.contains("keep")) {
      if (j.at("keep") != "summary") throw std::runtime_error("keep " + j.at("keep").dump());
      spec.keep_traces = false;
    }
    if (!j.at("runs").is_number_unsigned() || j.at("runs").get<std::uint64_t>() != spec.run_count())
      throw std::runtime_error("run count");
    if (auto why = ResolvedSweepProblem(spec); !why.empty()) throw std::runtime_error(why);
    return spec;
  } catch (const std::exception& e) {
    return BadInput(path.string(), 0, "",
                    std::string("malformed resolved sweep (was it edited by hand? run `tocsim "
                                "sweep` again from the sweep file): ") +
                        e.what());
  }
}

}  // namespace tocsim::io

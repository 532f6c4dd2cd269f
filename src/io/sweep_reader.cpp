#include "io/sweep_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/text.h"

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
  const auto integer = [&](const YAML::Node& v, const std::string& key, long long lo) -> core::Result<long long> {
    long long x = 0;
    if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x)) {
      return BadInput(file, Line(v), key, "expected an integer, got '" + (v.IsScalar() ? v.Scalar() : std::string("a list or map")) + "'");
    }
    if (x < lo) return BadInput(file, Line(v), key, "must be at least " + std::to_string(lo) + ", got " + v.Scalar());
    return x;
  };
  if (n.IsSequence()) {
    if (n.size() == 0) return BadInput(file, Line(n), "seeds", "an empty seed list gives no runs");
    for (std::size_t k = 0; k < n.size(); ++k) {
      auto s = integer(n[k], "seeds[" + std::to_string(k) + "]", 0);
      if (!s) return s.error();
      seeds.push_back(static_cast<std::uint64_t>(*s));
    }
    return seeds;
  }
  auto count = integer(n, "seeds", 1);
  if (!count) return count.error();
  if (static_cast<std::uint64_t>(*count) > kMaxSweepRuns) {
    return BadInput(file, Line(n), "seeds", "more seeds than the " + std::to_string(kMaxSweepRuns) + " runs a sweep may have");
  }
  for (long long s = 1; s <= *count; ++s) seeds.push_back(static_cast<std::uint64_t>(s));
  return seeds;
}

core::Result<std::vector<SweepAxis>> ReadAxes(const YAML::Node& n, const std::string& file) {
  if (!n.IsMap() || n.size() == 0) {
    return BadInput(file, Line(n), "axes", "expected a map of world keys to lists of values, such as tau_max: [0.02, 0.05]");
  }
  std::vector<SweepAxis> axes;
  for (auto it = n.begin(); it != n.end(); ++it) {
    SweepAxis axis;
    axis.key = it->first.Scalar();
    const std::string key = "axes." + axis.key;
    if (std::any_of(axes.begin(), axes.end(), [&](const SweepAxis& a) { return a.key == axis.key; })) {
      return BadInput(file, Line(it->first), key, "duplicate axis");
    }
    const YAML::Node values = it->second;
    if (!values.IsSequence()) {
      return BadInput(file, Line(values), key, "expected a list of values, such as [0.02, 0.05]");
    }
    if (values.size() == 0) return BadInput(file, Line(values), key, "an empty axis gives no runs");
    for (std::size_t k = 0; k < values.size(); ++k) {
      axis.values.push_back(ValueText(values[k]));
      axis.lines.push_back(Line(values[k]));
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

}  // namespace

std::uint64_t SweepSpec::point_count() const {
  std::uint64_t n = 1;
  for (const SweepAxis& a : axes) n *= a.values.size();
  return n;
}

std::uint64_t SweepSpec::run_count() const { return point_count() * seeds_per_point(); }

core::Result<SweepSpec> ParseSweep(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return BadInput(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) return BadInput(file, 1, "", "a sweep file must be a YAML map with world: and axes:");
  const std::vector<std::string> allowed = {"name", "world", "axes", "seeds"};
  std::vector<std::string> seen;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      return BadInput(file, Line(it->first), key,
                      "unknown key" + core::DidYouMean(key, allowed) + "; a sweep file has name, world, axes, seeds");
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
  const YAML::Node world = root["world"];
  if (!world.IsScalar() || world.Scalar().empty()) return BadInput(file, Line(world), "world", "expected the path of the base world file");
  spec.world = fs::path(world.Scalar()).is_absolute()
                   ? world.Scalar()
                   : (fs::path(file).parent_path() / world.Scalar()).lexically_normal().string();
  if (!fs::is_regular_file(spec.world)) {
    return BadInput(file, Line(world), "world", "the world '" + world.Scalar() + "' does not exist or is not a file (looked for " + spec.world + ")");
  }
  spec.name = fs::path(file).stem().string();
  if (const YAML::Node name = root["name"]) {
    const std::string n = name.IsScalar() ? name.Scalar() : "";
    if (n.empty() || n.find_first_of("/\\") != std::string::npos || n == "." || n == ".." ||
        std::any_of(n.begin(), n.end(), [](unsigned char c) { return c < 0x20; })) {
      return BadInput(file, Line(name), "name", "expected a name usable as a folder (no '/', '\\', '.', '..' or control characters)");
    }
    spec.name = n;
  }
  auto axes = ReadAxes(root["axes"], file);
  if (!axes) return axes.error();
  spec.axes = std::move(*axes);
  if (const YAML::Node seeds = root["seeds"]) {
    auto s = ReadSeeds(seeds, file);
    if (!s) return s.error();
    spec.seeds = std::move(*s);
    spec.seeds_line = Line(seeds);
    for (const SweepAxis& a : spec.axes) {
      if (a.key == "noise.seed") {
        return BadInput(file, spec.seeds_line, "seeds", "axes.noise.seed and seeds both set the seed; keep one");
      }
    }
  }
  // the product, without overflowing on the way
  double runs = static_cast<double>(spec.seeds_per_point());
  std::string product = spec.seeds.empty() ? "" : std::to_string(spec.seeds.size()) + " seeds";
  for (const SweepAxis& a : spec.axes) {
    runs *= static_cast<double>(a.values.size());
    product = std::to_string(a.values.size()) + (product.empty() ? "" : " x ") + product;
  }
  if (runs > static_cast<double>(kMaxSweepRuns)) {
    return BadInput(file, Line(root["axes"]), "axes",
                    "the sweep has " + product + " = " + std::to_string(static_cast<long long>(runs)) +
                        " runs, more than the " + std::to_string(kMaxSweepRuns) + " allowed; split it into several sweeps");
  }
  return spec;
}

core::Result<SweepSpec> ReadSweepFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return BadInput(path, 0, "", "cannot read the sweep file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSweep(text.str(), path);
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

model::WorldOverrides RunOverrides(const SweepSpec& spec, std::uint64_t run) {
  const SweepRun r = DecomposeRun(spec, run);
  model::WorldOverrides out;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const SweepAxis& axis = spec.axes[a];
    const std::size_t k = r.value_index[a];
    model::WorldOverride o(axis.key, axis.values[k]);
    o.origin = spec.file;
    o.origin_line = axis.lines[k];
    o.origin_key = "axes." + axis.key + "[" + std::to_string(k) + "]";
    o.world_key_in_message = true;
    out.push_back(std::move(o));
  }
  if (!spec.seeds.empty()) {
    model::WorldOverride o("noise.seed", std::to_string(spec.seeds[r.seed_index]));
    o.origin = spec.file;
    o.origin_line = spec.seeds_line;
    o.origin_key = "seeds[" + std::to_string(r.seed_index) + "]";
    o.world_key_in_message = true;
    out.push_back(std::move(o));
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
    axes.push_back({{"key", a.key}, {"values", a.values}, {"lines", a.lines}});
  }
  j["axes"] = std::move(axes);
  j["seeds"] = spec.seeds;
  j["seeds_line"] = spec.seeds_line;
  return j.dump(2) + "\n";
}

core::Result<SweepSpec> ReadSweepJson(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return BadInput(path.string(), 0, "", "cannot read the resolved sweep (is " + path.parent_path().string() + " a sweep folder made by `tocsim sweep`?)");
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    SweepSpec spec;
    spec.name = j.at("name").get<std::string>();
    spec.file = j.at("sweep_file").get<std::string>();
    spec.world = j.at("world").get<std::string>();
    for (const auto& a : j.at("axes")) {
      spec.axes.push_back({a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>(),
                           a.at("lines").get<std::vector<int>>()});
    }
    spec.seeds = j.at("seeds").get<std::vector<std::uint64_t>>();
    spec.seeds_line = j.at("seeds_line").get<int>();
    if (j.at("runs").get<std::uint64_t>() != spec.run_count()) throw std::runtime_error("run count");
    return spec;
  } catch (const std::exception& e) {
    return BadInput(path.string(), 0, "", std::string("malformed resolved sweep: ") + e.what());
  }
}

}  // namespace tocsim::io

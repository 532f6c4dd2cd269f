// The schema table (io/world_schema.h) against the two things that must agree with it: the world
// reader (every table key is accepted with its default, every required one is required, and the
// reader allows exactly the table's keys under each map) and README.md's key reference block.
#include "io/world_schema.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "io/world_reader.h"

namespace tocsim::io {
namespace {

constexpr char kWorld[] =
    "robot: robot.urdf\n"
    "tau_max: 0.5\n"
    "duration: 1.0\n"
    "dt: 0.001\n"
    "reference: {v: 0.3, omega: 0.2}\n"
    "robots:\n"
    "  - {x: 0, y: 0}\n"
    "  - {x: 1, y: 0}\n";

// `robots[].x` -> `robots[0].x`, a path --set understands
std::string Concrete(std::string_view path) {
  std::string out(path);
  for (std::size_t at = out.find("[]"); at != std::string::npos; at = out.find("[]")) {
    out.replace(at, 2, "[0]");
  }
  return out;
}

// the overrides that give a key's parent the form the key belongs to
model::WorldOverrides Base(std::string_view path) {
  const std::string p(path);
  if (p.rfind("reference[]", 0) == 0) return {{"reference", "[{t: 0, v: 0.3, omega: 0.2}]"}};
  if (p.rfind("robots.", 0) == 0) return {{"robots", "{count: 3}"}};
  if (p.rfind("formation", 0) == 0) return {{"formation", "{shape: {kind: grid, spacing: 0.5}}"}};
  if (p == "controller.isolate" || p == "controller.deadline") {
    return {{"controller.plugin", "libmy_law.so"}, {"controller.isolate", "true"}};
  }
  return {};
}

core::Result<model::WorldSpec> Parse(const model::WorldOverrides& o) {
  return ParseWorldSpec(kWorld, "world.yaml", o);
}

// every value the reader derives from the keys, for "the default is what an absent key gives"
std::string Fingerprint(const model::WorldSpec& s) {
  std::ostringstream o;
  o.precision(17);
  const model::ControllerSpec& c = s.controller;
  o << s.left_joint << '|' << s.right_joint << '|' << s.tau_max_Nm << '|' << s.duration_s << '|'
    << s.dt_s << '|' << s.log_every << '|' << c.law << '|' << c.plugin_path << '|'
    << c.plugin_isolate << '|' << c.plugin_deadline_s << '|' << c.gain_auto << '|' << c.gain << '|'
    << static_cast<int>(c.alpha_max_mode) << '|' << c.alpha_max_value << '|';
  for (const auto& r : s.reference) o << r.t_s << ',' << r.v_mps << ',' << r.omega_radps << ';';
  for (const auto& r : s.robots) {
    o << r.x_m << ',' << r.y_m << ',' << r.yaw_rad << ',' << r.v_mps << ',' << r.omega_radps << ';';
  }
  o << '|' << s.noise.seed << '|' << s.noise.speed_std_radps << '|' << s.noise.torque_std_Nm << '|'
    << s.tol << '|' << s.wheel_inertia << '|' << s.engine << '|' << s.ground.friction << '|'
    << s.ground.rolling_friction << '|' << s.ground.spinning_friction << '|' << s.ground.restitution
    << '|' << s.bullet.solver_iterations << '|' << s.bullet.solver_tolerance_mps << '|'
    << s.bullet.substeps << '|' << s.bullet.contact_erp << '|' << s.bullet.max_joint_speed_radps
    << '|' << s.bullet.robot_friction << '|' << s.bullet.refine_substeps << '|' << s.topology << '|'
    << s.directed << '|';
  for (const auto& [i, j] : s.edges) o << i << '>' << j << ';';
  for (int p : s.pinned) o << p << ';';
  const model::FormationSpec& f = s.formation;
  o << '|' << s.noise.pose_std_m << ',' << s.noise.pose_std_rad << '|' << f.enabled << '|'
    << f.shape_kind << '|' << f.spacing_m << '|' << f.columns << '|';
  for (const Eigen::Vector2d& d : f.offsets) o << d[0] << ',' << d[1] << ';';
  o << '|' << f.origin.x_m << ',' << f.origin.y_m << ',' << f.origin.yaw_rad << '|'
    << f.bandwidth_auto << ',' << f.bandwidth_radps << '|' << f.damping << '|' << f.v_min_mps << '|'
    << f.tol_m << '|' << f.start_at_slots;
  return o.str();
}

bool IsMap(const WorldKey& k) { return k.type.find("map") != std::string_view::npos; }

TEST(WorldSchema, EveryKeyWithAValueDefaultLoadsWithIt) {
  int tried = 0;
  for (const WorldKey& k : WorldKeys()) {
    if (IsMap(k) || k.required || k.default_value.empty() || k.default_value.front() == '(') {
      continue;
    }
    // the same world without the key (a base that sets it to something else drops that)
    model::WorldOverrides without;
    for (const model::WorldOverride& b : Base(k.path)) {
      if (b.key != Concrete(k.path)) without.push_back(b);
    }
    auto absent = Parse(without);
    ASSERT_TRUE(absent.ok()) << k.path << ": " << absent.error().ToString();
    model::WorldOverrides o = without;
    o.emplace_back(Concrete(k.path), std::string(k.default_value));
    auto spec = Parse(o);
    ASSERT_TRUE(spec.ok()) << k.path << " = " << k.default_value << ": " << spec.error().ToString();
    EXPECT_EQ(Fingerprint(*spec), Fingerprint(*absent))
        << k.path << ": the table's default " << k.default_value
        << " is not what an absent key gives";
    ++tried;
  }
  EXPECT_GE(tried, 36);
}

// the reader fills absent keys from the table; model::WorldSpec's own initializers (used by code
// that builds a spec without a file) must say the same
TEST(WorldSchema, WorldSpecInitializersAreTheTableDefaults) {
  auto read = Parse({});
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  model::WorldSpec built;
  built.tau_max_Nm = read->tau_max_Nm;
  built.duration_s = read->duration_s;
  built.dt_s = read->dt_s;
  built.reference = read->reference;
  built.robots = read->robots;
  built.edges = read->edges;
  EXPECT_EQ(Fingerprint(built), Fingerprint(*read));
}

// a bound key's value as text, for the messages below
std::string Shown(const FieldRef& f) {
  std::ostringstream o;
  o.precision(17);
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, std::optional<double>>) {
          o << (p->has_value() ? std::to_string(**p) : "unset");
        } else {
          o << *p;
        }
      },
      f);
  return o.str();
}

// the member a row binds starts, in a spec built in code, at the row's default: what the reader
// gives an absent key
TEST(WorldSchema, EveryBoundMemberStartsAtItsRowsDefault) {
  int tried = 0;
  for (const WorldKey& k : WorldKeys()) {
    if (k.field == nullptr || !HasValueDefault(k)) continue;
    model::WorldSpec built;
    const FieldRef f = k.field(built);
    const YAML::Node d = YAML::Load(std::string(k.default_value));
    const bool same = std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            return false;  // an optional's default is computed
          } else {
            return d.as<T>() == *p;
          }
        },
        f);
    EXPECT_TRUE(same) << k.path << ": model::WorldSpec starts at " << Shown(f)
                      << ", the table's default is " << k.default_value;
    ++tried;
  }
  EXPECT_GE(tried, 25);
}

// no two rows fill one member
TEST(WorldSchema, EveryRowBindsItsOwnMember) {
  model::WorldSpec spec;
  std::map<const void*, std::string_view> seen;
  for (const WorldKey& k : WorldKeys()) {
    if (k.field == nullptr) continue;
    const void* at = std::visit([](auto* p) -> const void* { return p; }, k.field(spec));
    const auto [it, fresh] = seen.emplace(at, k.path);
    EXPECT_TRUE(fresh) << k.path << " and " << it->second << " fill the same member";
  }
}

// a value of the key's type in its range and choices, other than `now` ("" when none of the
// candidates is)
std::string OtherValue(const WorldKey& k, const FieldRef& now) {
  if (std::holds_alternative<bool*>(now)) return *std::get<bool*>(now) ? "false" : "true";
  if (std::holds_alternative<std::string*>(now)) {
    for (const std::string& c : ChoicesOf(k)) {
      if (c != *std::get<std::string*>(now)) return c;
    }
    return "";
  }
  const NumericRange r = RangeOf(k);
  for (double v : {0.25, 0.5, 2.0, 3.0, 7.0, 0.75}) {
    if ((r.lo && (r.lo->inclusive ? v < r.lo->value : v <= r.lo->value)) ||
        (r.hi && (r.hi->inclusive ? v > r.hi->value : v >= r.hi->value))) {
      continue;
    }
    const bool integral = !std::holds_alternative<double*>(now) &&
                          !std::holds_alternative<std::optional<double>*>(now);
    if (integral && v != std::floor(v)) continue;
    std::ostringstream o;
    o << v;
    if (o.str() != Shown(now)) return o.str();
  }
  return "";
}

// every bound key written in the file lands in its member: the binding, not a hand-written read,
// fills the spec
TEST(WorldSchema, EveryBoundKeyFillsItsMember) {
  int tried = 0;
  for (const WorldKey& k : WorldKeys()) {
    if (k.field == nullptr) continue;
    auto base = Parse(Base(k.path));
    ASSERT_TRUE(base.ok()) << k.path << ": " << base.error().ToString();
    const std::string value = OtherValue(k, k.field(*base));
    if (value.empty()) continue;
    model::WorldOverrides o = Base(k.path);
    o.emplace_back(Concrete(k.path), value);
    // dt also has to divide the duration
    if (k.path == "dt") o.emplace_back("duration", "1.0");
    auto spec = Parse(o);
    if (!spec.ok()) {
      ADD_FAILURE() << k.path << " = " << value << ": " << spec.error().ToString();
      continue;
    }
    model::WorldSpec expect = *base;
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, std::optional<double>>) {
            *p = YAML::Load(value).as<double>();
          } else {
            *p = YAML::Load(value).as<T>();
          }
        },
        k.field(expect));
    EXPECT_EQ(Shown(k.field(*spec)), Shown(k.field(expect))) << k.path << " = " << value;
    EXPECT_NE(Shown(k.field(*spec)), Shown(k.field(*base))) << k.path << " = " << value;
    ++tried;
  }
  EXPECT_GE(tried, 28);
}

// a bound string key with choices refuses any other name, and says which it takes
TEST(WorldSchema, EveryChoiceKeyRefusesAnUnknownName) {
  int tried = 0;
  for (const WorldKey& k : WorldKeys()) {
    if (ChoicesOf(k).empty()) continue;
    model::WorldOverrides o = Base(k.path);
    o.emplace_back(Concrete(k.path), "no_such_name");
    auto spec = Parse(o);
    ASSERT_FALSE(spec.ok()) << k.path;
    const std::string msg = spec.error().ToString();
    EXPECT_NE(msg.find("unknown " + std::string(ChoiceWordsOf(k).one) + " 'no_such_name'; "),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find(ChoicesOf(k).back()), std::string::npos) << msg;
    ++tried;
  }
  EXPECT_GE(tried, 6);
}

TEST(WorldSchema, EveryRequiredKeyIsRequired) {
  for (const WorldKey& k : WorldKeys()) {
    if (!k.required) continue;
    model::WorldOverrides o = Base(k.path);
    ASSERT_TRUE(Parse(o).ok()) << k.path;
    model::WorldOverride erase;
    erase.key = Concrete(k.path);
    erase.erase = true;
    o.push_back(erase);
    auto spec = Parse(o);
    ASSERT_FALSE(spec.ok()) << k.path
                            << " is required in the table but the reader does not need it";
    EXPECT_NE(spec.error().ToString().find("missing required key"), std::string::npos)
        << spec.error().ToString();
  }
}

// an unknown key under every map lists what is allowed there: exactly the table's children
TEST(WorldSchema, ReaderAllowsExactlyTheTableKeys) {
  std::vector<std::string> parents = {"", "reference[]", "robots[]"};
  for (const WorldKey& k : WorldKeys()) {
    if (IsMap(k)) parents.emplace_back(k.path);
  }
  for (const std::string& parent : parents) {
    const std::string key = parent.empty() ? "zz_unknown" : Concrete(parent) + ".zz_unknown";
    model::WorldOverrides o = Base(parent == "robots" ? "robots.count" : parent);
    o.emplace_back(key, "1");
    auto spec = Parse(o);
    ASSERT_FALSE(spec.ok()) << key << " was accepted";
    std::string allowed;
    for (const std::string& c : WorldChildKeys(parent))
      allowed += (allowed.empty() ? "" : ", ") + c;
    EXPECT_FALSE(allowed.empty()) << parent;
    EXPECT_NE(spec.error().ToString().find("allowed here: " + allowed), std::string::npos)
        << parent << ": " << spec.error().ToString();
  }
}

TEST(WorldSchema, RangeTextGivesTheBoundsTheReaderEnforces) {
  const NumericRange gain = RangeOf(*FindWorldKey("controller.gain"));
  ASSERT_TRUE(gain.lo && gain.hi);
  EXPECT_EQ(gain.lo->value, 0.0);
  EXPECT_FALSE(gain.lo->inclusive);
  EXPECT_EQ(gain.hi->value, 1e9);
  EXPECT_TRUE(gain.hi->inclusive);
  EXPECT_EQ(gain.hi->text, "1e9");
  const NumericRange log_every = RangeOf(*FindWorldKey("log_every"));
  EXPECT_TRUE(log_every.interval);
  EXPECT_EQ(log_every.hi->value, 1e9);
  // "<= duration" names no number: the reader checks it by hand
  const NumericRange dt = RangeOf(*FindWorldKey("dt"));
  EXPECT_TRUE(dt.lo && !dt.hi);
  EXPECT_FALSE(RangeOf(*FindWorldKey("name")).lo);
  EXPECT_EQ(FindWorldKey("robots[12].x"), FindWorldKey("robots[].x"));
  EXPECT_EQ(FindWorldKey("graph.nothing"), nullptr);
  EXPECT_EQ(ChoicesOf(*FindWorldKey("engine")), (std::vector<std::string>{"ideal", "bullet"}));
  EXPECT_TRUE(ChoicesOf(*FindWorldKey("tau_max")).empty());
}

std::string Written(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

// every numeric bound of the table rejects a value just beyond it, and an inclusive lower bound
// is accepted: the table is what the reader checks
TEST(WorldSchema, EveryNumericRangeIsEnforced) {
  int bounds = 0;
  for (const WorldKey& k : WorldKeys()) {
    const NumericRange r = RangeOf(k);
    const bool integer = k.type == "integer";
    const std::string key = Concrete(k.path);
    const auto parse = [&](const std::string& value) {
      model::WorldOverrides o = Base(k.path);
      o.emplace_back(key, value);
      return Parse(o);
    };
    const double step = integer ? 1.0 : 1e-3;
    if (r.lo) {
      const double below = r.lo->inclusive ? r.lo->value - step : r.lo->value;
      auto spec = parse(Written(below));
      ASSERT_FALSE(spec.ok()) << key << " = " << below << " was accepted";
      EXPECT_NE(spec.error().ToString().find(key + ": "), std::string::npos)
          << spec.error().ToString();
      if (r.lo->inclusive) {
        auto at = parse(Written(r.lo->value));
        EXPECT_TRUE(at.ok()) << key << " = " << r.lo->value << ": " << at.error().ToString();
      }
      ++bounds;
    }
    if (r.hi) {
      const double above = r.hi->inclusive ? r.hi->value + step : r.hi->value;
      auto spec = parse(Written(above));
      ASSERT_FALSE(spec.ok()) << key << " = " << above << " was accepted";
      EXPECT_NE(spec.error().ToString().find(key + ": must be"), std::string::npos)
          << spec.error().ToString();
      ++bounds;
    }
  }
  EXPECT_GE(bounds, 30);
}

TEST(WorldSchema, RangeErrorsCarryTheKeysNote) {
  auto spec = Parse({{"convergence.tol", "1.5"}});
  ASSERT_FALSE(spec.ok());
  EXPECT_NE(spec.error().ToString().find(
                "convergence.tol: must be below 1 (a fraction of the initial error), got 1.5"),
            std::string::npos)
      << spec.error().ToString();
  for (const char* path : {"controller.gain", "controller.deadline", "convergence.tol"}) {
    EXPECT_FALSE(RangeNote(*FindWorldKey(path)).empty()) << path;
  }
}

TEST(WorldSchema, ReadmeBlockIsGeneratedFromTheTable) {
  std::ifstream in(std::string(TOCSIM_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const std::string begin = "<!-- world-keys:begin (scripts/world-keys.sh writes this) -->\n";
  const std::string end = "<!-- world-keys:end -->";
  const std::size_t b = readme.find(begin);
  const std::size_t e = readme.find(end);
  ASSERT_NE(b, std::string::npos) << "README.md has no " << begin;
  ASSERT_NE(e, std::string::npos) << "README.md has no " << end;
  ASSERT_LT(b, e);
  EXPECT_EQ(readme.substr(b + begin.size(), e - b - begin.size()), WorldKeysMarkdown())
      << "README.md's world key table differs from io/world_schema.cpp: run scripts/world-keys.sh";
}

TEST(WorldSchema, TextHasOneLinePerKey) {
  const std::string text = WorldKeysText();
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')),
            WorldKeys().size());
  EXPECT_NE(text.find("  tau_max"), std::string::npos);
  EXPECT_NE(text.find("bullet.refine_substeps"), std::string::npos);
}

// the units a sweep plot writes on its axes: from the doc's parenthesis, none where the doc names
// none (a count, a name) or its parenthesis is not a unit
TEST(WorldSchema, UnitsComeFromTheDocsParenthesis) {
  const auto unit = [](const char* key) {
    const WorldKey* k = FindWorldKey(key);
    EXPECT_NE(k, nullptr) << key;
    return k ? std::string(UnitOf(*k)) : std::string("?");
  };
  EXPECT_EQ(unit("tau_max"), "N m");
  EXPECT_EQ(unit("duration"), "s");
  EXPECT_EQ(unit("controller.gain"), "1/s") << "the unit before the comma of (1/s, eq. 20)";
  EXPECT_EQ(unit("robots[3].v"), "m/s");
  EXPECT_EQ(unit("name"), "") << "(the file name) is no unit";
  EXPECT_EQ(unit("controller.law"), "");
}

}  // namespace
}  // namespace tocsim::io

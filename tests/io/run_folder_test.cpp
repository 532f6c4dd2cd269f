// The run folder's declared schema: summary.json holds exactly the fields the table declares, in
// the table's order, and reads back through io::Summary to the values written.
#include "io/run_folder.h"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/world_reader.h"
#include "test_util.h"

namespace tocsim::io {
namespace {

using testing::TempDir;

// a formation world with pose noise: every conditional field of the table applies
model::World FormationWorld() {
  // with pose noise, and a heterogeneous team whose limits and wheels differ: every conditional
  // field of the summary applies
  auto w = LoadWorld(std::string(TOCSIM_SOURCE_DIR) + "/worlds/formation/wedge_figure8.yaml",
                     {{"noise.pose_std", "[0.001, 0.002]"},
                      {"robots[1].tau_max", "0.015"},
                      {"robots[2].wheel_radius_scale", "1.05"}});
  EXPECT_TRUE(w.ok()) << w.error().ToString();
  return std::move(*w);
}

// a summary whose every field is set, each to a distinct number
model::RunSummary FullSummary(const model::World& w) {
  model::RunSummary s;
  s.world = w.spec.name;
  s.engine = "bullet";
  s.law = "timeopt";
  s.n_robots = static_cast<int>(w.spec.robots.size());
  s.dt_s = 0.001;
  s.duration_s = 2.5;
  s.ticks = 2500;
  s.tau_max_Nm = 0.07;
  s.m = 1.1, s.J = 1.2, s.r = 1.3, s.b = 1.4, s.c1 = 1.5, s.c2 = 1.6, s.Iw = 1.7;
  s.gain = 3.5;
  s.alpha_max = HUGE_VAL;
  s.E0 = 12.25;
  s.convergence_time_s = 0.75;
  s.landing_time_s = 0.8;
  s.lower_bound_s = 0.5;
  s.optimality_ratio = 1.5;
  s.saturated_fraction = 0.25;
  s.max_abs_torque_Nm = 0.07;
  s.final_error = 1e-12;
  s.overshoot_rel = 0.125;
  s.max_crossings = 3;
  s.max_hops = 2;
  s.relay_bound_s = 0.55;
  s.reversals = 7;
  s.steady = {0.75, 0.01, 0.02, 0.03, 0.04, 0.05};
  s.has_slip = true;
  s.slip_max_mps = 0.031, s.slip_rms_mps = 0.011;
  model::RigidReport r;
  r.energy.motor_work_J = 1.0;
  r.energy.kinetic_change_J = 0.5;
  r.energy.potential_change_J = 0.25;
  r.energy.dissipated_J = 0.25;
  r.energy.created_max_J = 1e-7;
  r.energy.created_max_t_s = 0.3;
  r.energy.refined_ticks = 4;
  r.support.resize(static_cast<std::size_t>(s.n_robots), model::Support{0.8, 0.4});
  r.contacts.count = 2;
  r.contacts.first_t_s = 0.4;
  r.contacts.max_force_N = 9.5;
  r.contacts.pairs = {{0, 1}};
  r.warnings = {{"tilt", "a warning"}};
  s.rigid = r;
  s.warnings = r.warnings;
  s.stop = model::Anomaly{model::AnomalyKind::kTipped, 1, 0.9, 900, 80.0, 1.0, 0.1, "fell over"};
  model::FormationReport f;
  f.settle_time_s = 1.25;
  f.final_error_m = 0.01, f.rms_error_last_s_m = 0.02, f.max_error_m = 0.5;
  f.heading_error_max_rad = 0.3, f.tol_m = 0.05;
  f.bandwidth_radps = 2.0, f.v_bound_mps = 0.1, f.w_bound_radps = 0.2;
  s.formation = f;
  return s;
}

// every path of `j` down to its leaves (a list is a leaf)
void Leaves(const nlohmann::ordered_json& j, const std::string& prefix,
            std::vector<std::string>* out) {
  if (!j.is_object() || (j.empty() && !prefix.empty())) {
    out->push_back(prefix);
    return;
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    Leaves(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  }
}

TEST(SummaryFields, TheFileHoldsExactlyTheDeclaredFieldsInTheirOrder) {
  const model::World w = FormationWorld();
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(SummaryJson(FullSummary(w), w));
  std::vector<std::string> written;
  Leaves(j, "", &written);
  std::set<std::string> seen;
  std::size_t last = 0;
  for (const std::string& path : written) {
    const SummaryField* f = FindSummaryField(path);
    ASSERT_NE(f, nullptr) << path << " is written but not declared in io/run_folder.cpp";
    const std::size_t at = static_cast<std::size_t>(f - SummaryFields().data());
    EXPECT_GE(at, last) << path << " is out of the table's order";
    last = at;
    // a path and the objects that hold it (the anomaly row writes its object whole)
    seen.insert(path);
    for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', dot + 1))
      seen.insert(path.substr(0, dot));
  }
  // with every condition met, every declared field is written
  for (const SummaryField& f : SummaryFields()) {
    EXPECT_TRUE(seen.count(std::string(f.path))) << f.path << " is declared but never written";
    EXPECT_FALSE(f.type.empty() || f.engines.empty() || f.meaning.empty()) << f.path;
  }
}

TEST(SummaryFields, AnIdealRunWithoutAFormationLeavesOutWhatDoesNotApply) {
  auto w = LoadWorld(std::string(TOCSIM_SOURCE_DIR) + "/worlds/six_robots.yaml");
  ASSERT_TRUE(w.ok());
  model::RunSummary s = FullSummary(*w);
  s.engine = "ideal";
  s.rigid.reset();
  s.has_slip = false;
  s.formation.reset();
  s.stop.reset();
  auto summary = Summary::Parse(SummaryJson(s, *w), "summary.json");
  ASSERT_TRUE(summary.ok());
  for (const SummaryField& f : SummaryFields()) {
    const bool all = f.engines == "all" || f.engines == "up to 200,000 edges";
    const bool anomaly_part = std::string(f.path).rfind("anomaly.", 0) == 0;
    EXPECT_EQ(summary->Present(f.path), all && !anomaly_part) << f.path;
  }
  EXPECT_TRUE(summary->Present("anomaly"));  // null: the run finished
  EXPECT_FALSE(summary->Has("anomaly"));
  EXPECT_EQ(*summary->Number("lower_bound"), 0.5);  // a bound again without a formation
}

TEST(Summary, ReadsBackEveryNumberWritten) {
  const model::World w = FormationWorld();
  const model::RunSummary s = FullSummary(w);
  TempDir dir;
  ASSERT_TRUE(WriteRunFolder(dir.path(), s, w).ok());
  auto j = Summary::Read(dir.path());
  ASSERT_TRUE(j.ok()) << j.error().ToString();
  EXPECT_EQ(*j->Text("engine"), "bullet");
  EXPECT_EQ(*j->Number("dt"), s.dt_s);
  EXPECT_EQ(*j->Number("params.Iw"), s.Iw);
  EXPECT_EQ(*j->Number("alpha_max"), HUGE_VAL);  // written as the string "inf"
  EXPECT_EQ(*j->Number("steady_state.accel_error_rms_rel"), 0.04);
  EXPECT_EQ(*j->Number("energy.created_max_J"), 1e-7);
  EXPECT_EQ(*j->Number("formation.settle_time"), 1.25);
  EXPECT_FALSE(j->Has("lower_bound"));  // null under a formation
  EXPECT_TRUE(j->Present("lower_bound"));
  EXPECT_EQ(*j->Text("anomaly.kind"), "tipped");
  EXPECT_EQ(*j->Unsigned("noise.seed"), w.spec.noise.seed);
  EXPECT_EQ(j->Numbers("support.wheel_load_fraction")->size(), w.spec.robots.size());
  EXPECT_EQ(j->Pairs("formation.offsets")->size(), w.spec.robots.size());
  const nlohmann::json raw = nlohmann::json::parse(j->text());
  EXPECT_EQ(raw["warnings"],
            nlohmann::json::parse(R"([{"kind": "tilt", "message": "a warning"}])"));
  auto schedule = j->Rows("reference_schedule", {"t", "wR", "wL"});
  ASSERT_TRUE(schedule.ok());
  EXPECT_EQ(schedule->size(), w.spec.reference.size());
  EXPECT_EQ(j->Number("convergence_time"), s.convergence_time_s);
  // the folder holds what a run owns, each named once (the trace is the trace writer's: either
  // format; a robot without meshes has no mesh folder)
  EXPECT_FALSE(std::filesystem::exists(dir.path() / kMeshDir));
  for (const std::string& name : RunOwnedFiles()) {
    if (name != kTraceFile && name != kTraceH5File && name != kProfileFile && name != kMeshDir) {
      EXPECT_TRUE(std::filesystem::exists(dir.path() / name)) << name;
    }
  }
}

TEST(Summary, BadFilesAreBadInputNamingTheFile) {
  TempDir dir;
  auto missing = Summary::Read(dir.path());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().exit_code(), 2);
  EXPECT_NE(missing.error().ToString().find("summary.json"), std::string::npos);
  auto not_object = Summary::Parse("[1, 2]", "x/summary.json");
  ASSERT_FALSE(not_object.ok());
  EXPECT_NE(not_object.error().ToString().find("x/summary.json"), std::string::npos);
  auto truncated = Summary::Parse("{\"world\": \"a\", \"dt\": 0.0", "t.json");
  EXPECT_FALSE(truncated.ok());
  auto wrong_type = Summary::Parse("{\"dt\": \"fast\", \"graph\": {\"edges\": [[0]]}}", "w.json");
  ASSERT_TRUE(wrong_type.ok());
  EXPECT_FALSE(wrong_type->Number("dt").has_value());
  auto dt = wrong_type->RequireNumber("dt");
  ASSERT_FALSE(dt.ok());
  EXPECT_NE(dt.error().ToString().find("w.json: error: dt:"), std::string::npos)
      << dt.error().ToString();
  EXPECT_FALSE(wrong_type->Pairs("graph.edges").ok());
}

TEST(SummaryDeathTest, AnUndeclaredPathIsAProgrammingError) {
  auto j = Summary::Parse("{}", "s.json");
  ASSERT_TRUE(j.ok());
  EXPECT_DEATH((void)j->Number("convergence_tme"), "check failed");
}

TEST(SummaryFields, TheMarkdownTableHasOneRowPerField) {
  const std::string md = SummaryFieldsMarkdown();
  std::size_t rows = 0;
  for (const char c : md) rows += c == '\n';
  EXPECT_EQ(rows, SummaryFields().size() + 2);
  EXPECT_NE(md.find("| `energy.created_max_J` | number | J | bullet |"), std::string::npos);
}

TEST(SummaryFields, ReadmeTableIsGeneratedFromTheTable) {
  const std::string readme = testing::ReadFile(std::string(TOCSIM_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- summary-fields:begin (scripts/world-keys.sh writes this) -->\n";
  const std::size_t b = readme.find(begin);
  const std::size_t e = readme.find("<!-- summary-fields:end -->");
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(readme.substr(b + begin.size(), e - b - begin.size()), SummaryFieldsMarkdown())
      << "README.md's summary table differs from io/run_folder.cpp: run scripts/world-keys.sh";
}

}  // namespace
}  // namespace tocsim::io

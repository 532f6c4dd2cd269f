// The law table (control/law_table.h): a row for every law of model/law.h, the factory by name,
// and the gains and the formation's inner rate each row resolves to.
#include "control/law_table.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace tocsim::control {
namespace {

// an undirected path 0 - 1 - 2 pinned at 0: H's diagonal is (2, 2, 1); dt 1 ms, k = 2
model::World PathWorld(const std::string& law) {
  model::World w;
  w.spec.dt_s = 0.001;
  w.spec.controller.law = law;
  w.spec.controller.gain = 2.0;
  w.graph = model::Graph::FromEdges(3, {{0, 1}, {1, 0}, {1, 2}, {2, 1}}, {0});
  return w;
}

TEST(LawTable, EveryLawHasARowAndItsFactoryMakesThatLaw) {
  for (const model::LawInfo& law : model::kLaws) {
    const LawRow* row = FindLawRow(law.name);
    ASSERT_NE(row, nullptr) << law.name;
    EXPECT_EQ(row->id, law.id);
    const model::World w = PathWorld(std::string(law.name));
    ControlSetup setup;
    setup.graph = &w.graph;
    setup.params = {1.0, 0.01, 0.05, 0.1, 1e-5};
    auto c = MakeBuiltinController(std::string(law.name), setup);
    ASSERT_TRUE(c) << c.error().ToString();
    EXPECT_EQ((*c)->name(), law.name);
  }
  EXPECT_EQ(FindLawRow("libmylaw"), nullptr);
  const model::World w = PathWorld("timeopt_local");
  ControlSetup setup;
  setup.graph = &w.graph;
  auto bad = MakeBuiltinController("timeopt_local", setup);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().ToString().find("unknown law 'timeopt_local'; built-in laws: consensus, "
                                        "timeopt, timeopt-local, relay (did "
                                        "you mean 'timeopt-local'?); or a law of your own"),
            std::string::npos)
      << bad.error().ToString();
}

TEST(LawTable, AutoCapIsTheNoOvershootGainAndTheBaselinesAlphaIsOne) {
  model::World w = PathWorld("timeopt");
  EXPECT_DOUBLE_EQ(ResolveGains(w).alpha_max, 1.0 / (0.001 * 2.0 * 2.0));
  w.spec.controller.alpha_max_mode = model::ControllerSpec::AlphaMax::kInf;
  EXPECT_TRUE(std::isinf(ResolveGains(w).alpha_max));
  w.spec.controller.alpha_max_mode = model::ControllerSpec::AlphaMax::kValue;
  w.spec.controller.alpha_max_value = 40.0;
  EXPECT_DOUBLE_EQ(ResolveGains(w).alpha_max, 40.0);
  w.spec.controller.law = "consensus";
  w.spec.controller.gain_auto = true;
  EXPECT_DOUBLE_EQ(ResolveGains(w).alpha_max, 1.0);
  EXPECT_DOUBLE_EQ(ResolveGains(w).gain, 1.0 / (0.001 * 2.0));
}

TEST(LawTable, TheInnerRateIsTheRowsAndNeverFasterThanATick) {
  const ResolvedGains g{2.0, 100.0};
  EXPECT_DOUBLE_EQ(InnerRateOf(PathWorld("consensus"), g), 2.0);
  EXPECT_DOUBLE_EQ(InnerRateOf(PathWorld("timeopt"), g), 200.0);
  EXPECT_DOUBLE_EQ(InnerRateOf(PathWorld("timeopt-local"), g), 200.0);
  EXPECT_DOUBLE_EQ(InnerRateOf(PathWorld("relay"), g), 1000.0);
  model::World plugin = PathWorld("");  // a plugin: deadbeat
  plugin.spec.controller.plugin_path = "libmy_law.so";
  EXPECT_DOUBLE_EQ(InnerRateOf(plugin, g), 1000.0);
  EXPECT_DOUBLE_EQ(InnerRateOf(PathWorld("timeopt"), {2.0, 1e6}), 1000.0);
}

}  // namespace
}  // namespace tocsim::control

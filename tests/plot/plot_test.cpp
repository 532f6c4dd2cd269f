// `tocsim plot`: PNGs of the expected size for run, laws and compare folders; clear errors.
#include "plot/plot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "app/run_pipeline.h"
#include "plot/gnuplot.h"
#include "plot/run_data.h"
#include "png_util.h"

namespace tocsim::plot {
namespace {

namespace fs = std::filesystem;
using testing::PngSize;

const char* const kWorld = TOCSIM_SOURCE_DIR "/tests/data/plot/three_robots.yaml";
const char* const kFormationWorld = TOCSIM_SOURCE_DIR "/tests/data/plot/formation_three.yaml";

// a fresh scratch folder per test, removed afterwards
class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("tocsim_plot_test_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // runs the plot test world (or `world_file`) on the ideal engine into `out`
  model::RunSummary Run(const fs::path& out, app::RunOverrides overrides = {},
                        const char* world_file = kWorld) {
    auto world = app::LoadWorldWithOverrides(world_file, overrides);
    EXPECT_TRUE(world.ok()) << (world.ok() ? "" : world.error().ToString());
    app::RunRequest request;
    request.out_dir = out;
    request.quiet = true;
    auto summary = app::RunWorld(*world, request);
    EXPECT_TRUE(summary.ok()) << (summary.ok() ? "" : summary.error().ToString());
    return *summary;
  }

  static void ExpectPngs(const std::vector<fs::path>& pngs, int width, int height) {
    for (const fs::path& png : pngs) {
      ASSERT_TRUE(fs::exists(png)) << png;
      EXPECT_GT(fs::file_size(png), 1000u) << png;
      const auto size = PngSize(png);
      ASSERT_TRUE(size.has_value()) << png << " is not a PNG";
      EXPECT_EQ(size->first, static_cast<std::uint32_t>(width)) << png;
      EXPECT_EQ(size->second, static_cast<std::uint32_t>(height)) << png;
    }
  }

  static std::vector<std::string> Names(const std::vector<fs::path>& pngs, const fs::path& root) {
    std::vector<std::string> names;
    for (const fs::path& p : pngs) names.push_back(fs::relative(p, root).string());
    return names;
  }

  // no temporary outputs left behind anywhere under `root`
  static void ExpectNoTemporaries(const fs::path& root) {
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
    }
  }

  fs::path dir_;
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST_F(PlotTest, RunFolderGetsFourPngsOfTheRequestedSize) {
  Run(dir_ / "run");
  PlotOptions options;
  options.width_px = 640;
  options.height_px = 400;
  auto pngs = PlotFolder(dir_ / "run", dir_ / "out", options);
  ASSERT_TRUE(pngs.ok()) << pngs.error().ToString();
  EXPECT_EQ(Names(*pngs, dir_ / "out"),
            (std::vector<std::string>{"wheel_speeds.png", "wheel_accelerations.png", "torques.png",
                                      "error.png"}));
  ExpectPngs(*pngs, 640, 400);
  ExpectNoTemporaries(dir_);
  EXPECT_TRUE(fs::exists(dir_ / "out/gnuplot/torques.gp"));
}

TEST_F(PlotTest, ErrorCurveFromTheTraceMatchesTheSimulatorsConvergenceTime) {
  // E(t)/E0 is recomputed from trace.csv and summary.json's q_r; with every tick logged, its
  // first time inside the tol band for good is the t_c the tick loop measured (ALGORITHM.md 5)
  const model::RunSummary summary = Run(dir_ / "run");
  ASSERT_TRUE(summary.convergence_time_s.has_value());
  auto pngs = PlotFolder(dir_ / "run", dir_ / "out", PlotOptions{});
  ASSERT_TRUE(pngs.ok()) << pngs.error().ToString();
  std::istringstream data(ReadText(dir_ / "out/gnuplot/error.dat"));
  std::string line;
  std::vector<std::pair<double, double>> points;
  while (std::getline(data, line)) {
    if (line.empty() || line[0] == '#') continue;
    double t = 0, e = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf", &t, &e), 2) << line;
    points.emplace_back(t, e);
  }
  // one sample per tick plus the final state: ticks + 1 rows
  ASSERT_EQ(points.size(), static_cast<std::size_t>(summary.ticks) + 1);
  // the first row is E0 / E0 on the true initial speeds; one rounding of the division allowed
  EXPECT_NEAR(points.front().second, 1.0, 1e-15);
  double t_c = points.front().first;
  for (const auto& [t, e] : points) {
    if (e > 0.02)
      t_c = -1;
    else if (t_c < 0)
      t_c = t;
  }
  // same tick times, so the same double
  EXPECT_EQ(t_c, *summary.convergence_time_s);
}

// F(t) = max_i ||(x, y) - (sx, sy)|| per logged time, recomputed from trace.csv's own columns
std::map<double, double> FormationErrorOfTrace(const fs::path& trace) {
  std::istringstream in(ReadText(trace));
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::size_t> col;
  {
    std::istringstream header(line);
    std::string name;
    for (std::size_t c = 0; std::getline(header, name, ','); ++c) col[name] = c;
  }
  std::map<double, double> F;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    const double d =
        std::hypot(v.at(col.at("x")) - v.at(col.at("sx")), v.at(col.at("y")) - v.at(col.at("sy")));
    double& f = F[v.at(col.at("t"))];
    f = std::max(f, d);
  }
  return F;
}

TEST_F(PlotTest, AHeterogeneousTeamsErrorCurveIsTheLoopsAndItsTraceIsInOwnWheelSpeeds) {
  // robots on wheels 1.3 and 0.8 times the URDF's: the trace keeps each robot's own wheel speeds
  // and accelerations, summary.json its r_i / r, and the error recomputed from them is the loop's
  // E (README, "Heterogeneous teams"), from E0 to the final error
  app::RunOverrides o;
  o.set = {"robots[1].wheel_radius_scale=1.3", "robots[2].wheel_radius_scale=0.8",
           "robots[2].mass_scale=1.4"};
  const model::RunSummary summary = Run(dir_ / "run", o);
  auto run = LoadRun(dir_ / "run");
  ASSERT_TRUE(run.ok()) << run.error().ToString();
  ASSERT_EQ(run->speed_scale.size(), static_cast<std::size_t>(run->n_robots));
  EXPECT_EQ(run->speed_scale[1], 1.3);
  ASSERT_FALSE(run->error.empty());
  EXPECT_NEAR(run->error.front() / summary.E0, 1.0, 1e-12);
  EXPECT_NEAR(run->error.back(), summary.final_error, 1e-9 * summary.E0);
  // aR is the change of the robot's own wR over a tick
  const RobotSeries& r1 = run->robots[1];
  const double dt = r1.t_s[1] - r1.t_s[0];
  for (std::size_t k = 1; k < 50; ++k) {
    EXPECT_NEAR(r1.aR[k], (r1.wR[k] - r1.wR[k - 1]) / dt, 1e-6 * std::max(1.0, std::abs(r1.aR[k])))
        << "tick " << k;
  }
}

TEST_F(PlotTest, FormationRunGetsItsErrorAndPathPlots) {
  const model::RunSummary summary = Run(dir_ / "run", {}, kFormationWorld);
  auto pngs = PlotFolder(dir_ / "run", dir_ / "out", PlotOptions{});
  ASSERT_TRUE(pngs.ok()) << pngs.error().ToString();
  EXPECT_EQ(Names(*pngs, dir_ / "out"),
            (std::vector<std::string>{"wheel_speeds.png", "wheel_accelerations.png", "torques.png",
                                      "error.png", "formation_error.png", "formation_paths.png"}));
  ExpectPngs(*pngs, 1000, 600);
  ExpectNoTemporaries(dir_);
  // the x-y plot has equal axes; the F(t) plot marks the settle time the run measured
  EXPECT_NE(ReadText(dir_ / "out/gnuplot/formation_paths.gp").find("set size ratio -1"),
            std::string::npos);
  auto settle = summary.formation;
  ASSERT_TRUE(settle.has_value());
  ASSERT_TRUE(settle->settle_time_s.has_value());
  EXPECT_NE(ReadText(dir_ / "out/gnuplot/formation_error.gp")
                .find("set arrow from first " + Num(*settle->settle_time_s) + ", graph 0"),
            std::string::npos);
}

TEST_F(PlotTest, FormationErrorDataIsTheTracesF) {
  // every row behind the F(t) plot is F at that logged time, recomputed here from x, y, sx, sy
  Run(dir_ / "run", {}, kFormationWorld);
  auto pngs = PlotFolder(dir_ / "run", dir_ / "out", PlotOptions{});
  ASSERT_TRUE(pngs.ok()) << pngs.error().ToString();
  const std::map<double, double> F = FormationErrorOfTrace(dir_ / "run/trace.csv");
  std::istringstream data(ReadText(dir_ / "out/gnuplot/formation_error.dat"));
  std::string line;
  std::size_t rows = 0;
  double last_t = -1;
  while (std::getline(data, line)) {
    if (line.empty() || line[0] == '#') continue;
    double t = 0, f = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf", &t, &f), 2) << line;
    const auto it = F.find(t);
    ASSERT_NE(it, F.end()) << "t = " << t << " is not a logged time";
    // the same doubles through the same hypot and max: exact
    EXPECT_EQ(f, it->second) << "t = " << t;
    last_t = t;
    ++rows;
  }
  // thinned to at most 4000 rows over 6001 ticks, the first and the last kept
  EXPECT_GT(rows, 2000u);
  EXPECT_LE(rows, 4000u);
  EXPECT_EQ(last_t, F.rbegin()->first);
}

TEST_F(PlotTest, LawsFolderGetsOverlaysAndEachRunsPlots) {
  app::RunOverrides consensus;
  consensus.law = "consensus";
  Run(dir_ / "laws/consensus", consensus);
  Run(dir_ / "laws/timeopt");
  EXPECT_EQ(*ClassifyFolder(dir_ / "laws"), FolderKind::kLaws);
  auto pngs = PlotFolder(dir_ / "laws", dir_ / "laws/plots", PlotOptions{});
  ASSERT_TRUE(pngs.ok()) << pngs.error().ToString();
  const auto names = Names(*pngs, dir_ / "laws/plots");
  ASSERT_EQ(names.size(), 10u);
  EXPECT_EQ(names[0], "consensus/wheel_speeds.png");
  EXPECT_EQ(names[8], "laws_wheels.png");
  EXPECT_EQ(names[9], "laws_error.png");
  ExpectPngs(*pngs, 1000, 600);
  // figure 8's styles: dashed baseline, solid time-optimal
  const std::string script = ReadText(dir_ / "laws/plots/gnuplot/laws_wheels.gp");
  EXPECT_NE(script.find("dt 2 title \"consensus\""), std::string::npos) << script;
  EXPECT_NE(script.find("dt 1 title \"timeopt\""), std::string::npos) << script;
}

// T* = max |C (q_r - q0)| / tau_max: runs of two tau_max have two lower bounds, so the overlay
// marks none as the one T* and gives each curve its own in the key
TEST_F(PlotTest, OverlayOfRunsWithDifferentLowerBoundsMarksEachOne) {
  Run(dir_ / "same/timeopt");
  app::RunOverrides consensus;
  consensus.law = "consensus";
  Run(dir_ / "same/consensus", consensus);
  app::RunOverrides more_torque;
  more_torque.set = {"tau_max=1.0"};
  const double t1 = Run(dir_ / "mixed/a").lower_bound_s;
  const double t2 = Run(dir_ / "mixed/b", more_torque).lower_bound_s;
  ASSERT_GT(t1, t2);
  for (const char* folder : {"same", "mixed"}) {
    auto pngs = PlotFolder(dir_ / folder, dir_ / folder / "plots", PlotOptions{});
    ASSERT_TRUE(pngs.ok()) << pngs.error().ToString();
  }
  const std::string same = ReadText(dir_ / "same/plots/gnuplot/laws_error.gp");
  EXPECT_NE(same.find("s (lower bound)"), std::string::npos) << same;
  EXPECT_EQ(same.find(", T* = "), std::string::npos) << same;
  const std::string mixed = ReadText(dir_ / "mixed/plots/gnuplot/laws_error.gp");
  EXPECT_EQ(mixed.find("(lower bound)"), std::string::npos) << mixed;
  char key[64];
  for (const double t : {t1, t2}) {
    std::snprintf(key, sizeof(key), ", T* = %.4g s", t);
    EXPECT_NE(mixed.find(key), std::string::npos) << key << "\n" << mixed;
  }
}

TEST_F(PlotTest, CompareFolderOverlaysIdealAndRigidBodyRuns) {
  // a compare-like folder from three runs (the ideal engine stands in for bullet/ here: the
  // layout, not the engine, is what `plot` reads)
  Run(dir_ / "cmp/ideal");
  app::RunOverrides iw;
  iw.wheel_inertia = true;
  Run(dir_ / "cmp/ideal_iw", iw);
  app::RunOverrides stand_in;
  stand_in.wheel_inertia = true;
  stand_in.dt_s = 0.002;
  Run(dir_ / "cmp/bullet", stand_in);
  EXPECT_EQ(*ClassifyFolder(dir_ / "cmp"), FolderKind::kCompare);
  PlotOptions options;
  options.width_px = 800;
  options.height_px = 500;
  auto pngs = PlotFolder(dir_ / "cmp", dir_ / "cmp/plots", options);
  ASSERT_TRUE(pngs.ok()) << pngs.error().ToString();
  const auto names = Names(*pngs, dir_ / "cmp/plots");
  ASSERT_EQ(names.size(), 14u);
  EXPECT_EQ(names[4], "ideal_iw/wheel_speeds.png");
  EXPECT_EQ(names[8], "bullet/wheel_speeds.png");
  EXPECT_EQ(names[12], "compare_wheels.png");
  EXPECT_EQ(names[13], "compare_error.png");
  ExpectPngs(*pngs, 800, 500);
  ExpectNoTemporaries(dir_);
}

TEST_F(PlotTest, FolderWithoutTraceIsBadInputNamingIt) {
  fs::create_directories(dir_ / "empty/sub");
  auto pngs = PlotFolder(dir_ / "empty", dir_ / "out", PlotOptions{});
  ASSERT_FALSE(pngs.ok());
  EXPECT_EQ(pngs.error().exit_code(), 2);
  const std::string message = pngs.error().ToString();
  EXPECT_NE(message.find((dir_ / "empty").string()), std::string::npos) << message;
  EXPECT_NE(message.find("no trace.csv"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(PlotTest, MissingGnuplotNamesTheDebianPackage) {
  Run(dir_ / "run");
  PlotOptions options;
  options.gnuplot = "tocsim-test-no-such-gnuplot";
  auto pngs = PlotFolder(dir_ / "run", dir_ / "out", options);
  ASSERT_FALSE(pngs.ok());
  EXPECT_EQ(pngs.error().exit_code(), 1);
  EXPECT_NE(pngs.error().ToString().find("gnuplot-nox"), std::string::npos)
      << pngs.error().ToString();
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(PlotTest, TraceWithUnknownRobotIsBadInputWithFileAndLine) {
  Run(dir_ / "run");
  // robot 7 on the third data row (file line 4) of a three-robot run
  std::string trace = ReadText(dir_ / "run/trace.csv");
  std::size_t at = 0;
  for (int line = 0; line < 3; ++line) at = trace.find('\n', at) + 1;
  ASSERT_EQ(trace.substr(at, 4), "0,2,");
  trace.replace(at, 4, "0,7,");
  std::ofstream(dir_ / "run/trace.csv", std::ios::binary) << trace;
  auto pngs = PlotFolder(dir_ / "run", dir_ / "out", PlotOptions{});
  ASSERT_FALSE(pngs.ok());
  EXPECT_EQ(pngs.error().exit_code(), 2);
  const std::string message = pngs.error().ToString();
  EXPECT_NE(message.find("trace.csv:4: error: column robot"), std::string::npos) << message;
  EXPECT_NE(message.find("0..2"), std::string::npos) << message;
}

TEST_F(PlotTest, BarChartIsDeterministicAndOfTheRequestedSize) {
  const std::vector<BarRow> rows = {{"3 robots", "consensus", 1.2, 0.05},
                                    {"3 robots", "timeopt", 0.11, 0.05},
                                    {"6 robots", "consensus", std::nullopt, 0.07},
                                    {"6 robots", "timeopt", 0.17, 0.07}};
  const BarChartLabels labels{"Convergence time vs number of robots", "team size"};
  PlotOptions options;
  options.width_px = 700;
  options.height_px = 450;
  auto first = WriteBarChart(rows, labels, dir_ / "a/bars.png", options);
  ASSERT_TRUE(first.ok()) << first.error().ToString();
  auto second = WriteBarChart(rows, labels, dir_ / "b/bars.png", options);
  ASSERT_TRUE(second.ok()) << second.error().ToString();
  ExpectPngs({*first, *second}, 700, 450);
  EXPECT_EQ(ReadText(dir_ / "a/gnuplot/bars.gp"), ReadText(dir_ / "b/gnuplot/bars.gp"));
  EXPECT_EQ(ReadText(dir_ / "a/gnuplot/bars.dat"), ReadText(dir_ / "b/gnuplot/bars.dat"));
  // the missing t_c is marked, and each law has its own block with T* beside every bar
  const std::string data = ReadText(dir_ / "a/gnuplot/bars.dat");
  EXPECT_NE(data.find("# law consensus"), std::string::npos);
  EXPECT_NE(data.find(" NaN 0.07 0\n"), std::string::npos) << data;
  EXPECT_NE(ReadText(dir_ / "a/gnuplot/bars.gp").find("n.c."), std::string::npos);
}

TEST(PlotCommand, FolderWithoutTraceExitsWithTwo) {
  const fs::path empty =
      fs::temp_directory_path() / ("tocsim_plot_cli_" + std::to_string(getpid()));
  fs::create_directories(empty);
  const std::string command =
      std::string(TOCSIM_BINARY) + " plot " + empty.string() + " 2>" + (empty / "err").string();
  const int status = std::system(command.c_str());
  const std::string err = ReadText(empty / "err");
  fs::remove_all(empty);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(err.find(empty.string() + ": error: no trace.csv"), std::string::npos) << err;
}

TEST(PlotCommand, BadSizeExitsWithTwo) {
  const std::string command = std::string(TOCSIM_BINARY) + " plot . --size 50x20 2>/dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace tocsim::plot

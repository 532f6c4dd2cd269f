// External controller plugins through `tocsim run`: a plain-C law loaded by dlopen runs a world
// under the torque limit, converges, and matches the built-in law it re-implements; every way a
// plugin can be wrong gives a diagnostic with the world file and the line of controller.plugin.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

// the plugin does the built-in's arithmetic in the same order (and the build never contracts
// to FMA), so its trace should agree to the last bit; allow a few ulps of slack for libm
constexpr double kSameLawRelTol = 1e-12;
// the clamp is exact, so a torque never exceeds tau_max by more than rounding in the trace text
constexpr double kTorqueSlackNm = 1e-12;

struct RunResult {
  int exit_code = -1;
  std::string err;
  fs::path out;
};

fs::path TempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("tocsim_plugin_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// runs the real program: `tocsim run WORLD --out DIR -q ARGS`, stderr captured
RunResult TocsimRun(const fs::path& world, const fs::path& dir, const std::string& args = "") {
  RunResult r;
  r.out = dir / "out";
  fs::create_directories(dir);
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + TOCSIM_EXE + "' run '" + world.string() + "' --out '" +
                          r.out.string() + "' -q " + args + " > /dev/null 2> '" + err.string() +
                          "'";
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = ReadText(err);
  return r;
}

// a small world; `controller` is the whole controller line, which sits on line 8
fs::path WriteWorld(const fs::path& dir, const std::string& controller,
                    const std::string& topology = "path") {
  const fs::path p = dir / "world.yaml";
  std::ofstream(p) << "name: plugin-test\n"
                   << "robot: " << TOCSIM_SOURCE_DIR << "/models/burger/burger.urdf\n"
                   << "tau_max: 0.05\n"
                   << "duration: 2.0\n"
                   << "dt: 0.001\n"
                   << "reference: {v: 0.2, omega: 0.5}\n"
                   << "graph: {topology: " << topology << ", pinned: [0]}\n"
                   << controller << "\n"
                   << "noise: {seed: 3, speed_std: 0.01}\n"
                   << "robots:\n"
                   << "  - {x: 0.0, y: 0.0, v: 0.00, omega: 0.0}\n"
                   << "  - {x: -0.5, y: 0.5, v: 0.05, omega: 1.0}\n"
                   << "  - {x: -0.5, y: -0.5, v: 0.10, omega: -1.0}\n"
                   << "  - {x: -1.0, y: 1.0, v: 0.22, omega: -0.5}\n";
  return p;
}
constexpr int kControllerLine = 8;

std::string Plugin(const char* path) { return std::string("controller: {plugin: ") + path + "}"; }

struct Trace {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Trace ReadTrace(const fs::path& p) {
  Trace t;
  std::ifstream in(p);
  std::string line, cell;
  std::getline(in, line);
  std::stringstream h(line);
  while (std::getline(h, cell, ',')) t.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<double> row;
    while (std::getline(s, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    t.rows.push_back(std::move(row));
  }
  return t;
}

nlohmann::json ReadSummary(const fs::path& out) {
  return nlohmann::json::parse(ReadText(out / "summary.json"));
}

// a run stopped at tick 10 (t = 0.01 s): the folder holds ticks 0-9 of the 4 robots, all finite,
// and summary.json's anomaly block says why, when and for which robot (-1: none); nothing else is
// left beside it (no staging folder, no temporary file)
void ExpectStoppedFolder(const fs::path& dir, const std::string& detail_part, int robot) {
  ASSERT_TRUE(fs::exists(dir / "out" / "summary.json"));
  const nlohmann::json s = ReadSummary(dir / "out");
  const nlohmann::json& a = s["anomaly"];
  EXPECT_EQ(a["kind"], "controller");
  EXPECT_EQ(a["tick"], 10);
  EXPECT_DOUBLE_EQ(a["t"].get<double>(), 0.01);
  if (robot >= 0) {
    EXPECT_EQ(a["robot"], robot);
  } else {
    EXPECT_TRUE(a["robot"].is_null()) << a;
  }
  EXPECT_NE(a["detail"].get<std::string>().find(detail_part), std::string::npos) << a;
  const Trace t = ReadTrace(dir / "out" / "trace.csv");
  EXPECT_EQ(t.rows.size(), 4u * 10u);
  for (const auto& row : t.rows) {
    for (double v : row) EXPECT_TRUE(std::isfinite(v));
  }
  EXPECT_NEAR(t.rows.back()[t.col("t")], 0.009, 1e-12);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "world.yaml" || name == "stderr.txt" || name == "out")
        << "left behind: " << name;
  }
  for (const auto& e : fs::directory_iterator(dir / "out")) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "world.yaml" || name == "robot.urdf" || name == "trace.csv" ||
                name == "summary.json")
        << "in the folder: " << name;
  }
}

// the folder holds nothing after an interrupted run: no trace, no temporary file
void ExpectNothingWritten(const fs::path& dir) {
  EXPECT_FALSE(fs::exists(dir / "out"));
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "world.yaml" || name == "stderr.txt") << "left behind: " << name;
  }
}

TEST(PluginController, InfiniteTorqueStopsTheRunBeforeTheClamp) {
  const fs::path dir = TempDir("inf_torque");
  const RunResult r = TocsimRun(WriteWorld(dir, Plugin(INF_TORQUE_PLUGIN)), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("returned tauR = +inf for robot 1 at tick 10 (t = 0.01 s)"),
            std::string::npos)
      << r.err;
  ExpectStoppedFolder(dir, "returned tauR = +inf for robot 1 at tick 10", 1);
}

TEST(PluginController, NanAlphaStopsTheRun) {
  const fs::path dir = TempDir("nan_alpha");
  const RunResult r = TocsimRun(WriteWorld(dir, Plugin(NAN_ALPHA_PLUGIN)), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("returned alpha = NaN for robot 1 at tick 10"), std::string::npos) << r.err;
  ExpectStoppedFolder(dir, "returned alpha = NaN for robot 1", 1);
}

TEST(PluginController, CLawRunsUnderTheLimitConvergesAndMatchesBuiltinTimeOptLocal) {
  const fs::path dir = TempDir("match");
  const fs::path world = WriteWorld(dir, Plugin(TIMEOPT_LOCAL_C_PLUGIN));
  const RunResult plugin = TocsimRun(world, dir / "plugin");
  ASSERT_EQ(plugin.exit_code, 0) << plugin.err;
  // --law replaces the plugin with the built-in law, on the very same world and noise seed
  const RunResult builtin = TocsimRun(world, dir / "builtin", "--law timeopt-local");
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;

  const nlohmann::json s = ReadSummary(plugin.out);
  EXPECT_EQ(s["law"], "timeopt-local-c");
  const double tau_max = s["tau_max"];
  ASSERT_FALSE(s["convergence_time"].is_null()) << "the plugin's run did not converge";
  EXPECT_EQ(s["convergence_time"], ReadSummary(builtin.out)["convergence_time"]);

  const Trace a = ReadTrace(plugin.out / "trace.csv");
  const Trace b = ReadTrace(builtin.out / "trace.csv");
  ASSERT_EQ(a.header, b.header);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_EQ(a.rows.size() % 4, 0u);
  ASSERT_GE(a.rows.size(), 4u * 2000u);  // every tick logged
  const int tauR = a.col("tauR"), tauL = a.col("tauL"), alpha = a.col("alpha");
  int saturated_rows = 0;
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    // the limit holds on every tick, for every robot
    ASSERT_LE(std::abs(a.rows[r][tauR]), tau_max + kTorqueSlackNm) << "row " << r;
    ASSERT_LE(std::abs(a.rows[r][tauL]), tau_max + kTorqueSlackNm) << "row " << r;
    // timeopt-local: while alpha is below its cap, the robot's busiest motor sits at tau_max
    const double busiest = std::max(std::abs(a.rows[r][tauR]), std::abs(a.rows[r][tauL]));
    if (busiest >= tau_max * (1.0 - 1e-9)) ++saturated_rows;
    // the same law: every column equal
    for (std::size_t c = 0; c < a.header.size(); ++c) {
      const double x = a.rows[r][c], y = b.rows[r][c];
      ASSERT_LE(std::abs(x - y), kSameLawRelTol * std::max(1.0, std::abs(y)))
          << a.header[c] << " at row " << r;
    }
    ASSERT_GT(a.rows[r][alpha], 0.0);
  }
  EXPECT_GT(saturated_rows, 0) << "the law never used the full torque";
  // converged: the last tick's error is inside the band
  EXPECT_LE(s["final_error"].get<double>(), s["tol"].get<double>() * s["E0"].get<double>());
}

TEST(PluginController, ExampleWorldFindsThePluginByNameAndConverges) {
  const fs::path dir = TempDir("example");
  const RunResult r = TocsimRun(fs::path(TOCSIM_SOURCE_DIR) / "worlds/plugin_example.yaml", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = ReadSummary(r.out);
  EXPECT_EQ(s["law"], "timeopt-local-c");
  EXPECT_FALSE(s["convergence_time"].is_null());
  EXPECT_LE(s["max_abs_torque"].get<double>(), s["tau_max"].get<double>());
}

// a bad plugin: exit code 2 and `world.yaml:8: error: controller.plugin: ...what...`
void ExpectRejected(const std::string& name, const std::string& controller,
                    const std::string& what) {
  const fs::path dir = TempDir(name);
  const fs::path world = WriteWorld(dir, controller);
  const RunResult r = TocsimRun(world, dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(world.string() + ":" + std::to_string(kControllerLine) +
                       ": error: controller.plugin: "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
}

TEST(PluginController, MissingFileIsBadInputWithFileAndLine) {
  ExpectRejected("missing", Plugin("plugins/libnothere.so"),
                 "plugins/libnothere.so': no such file");
}

TEST(PluginController, MissingBareNameListsWhereItLooked) {
  ExpectRejected("missing_name", Plugin("nothere"), "libnothere.so");
}

TEST(PluginController, NonLibraryIsRejected) {
  // the URDF is a file, but not a shared library
  ExpectRejected("not_lib",
                 Plugin((std::string(TOCSIM_SOURCE_DIR) + "/models/burger/burger.urdf").c_str()),
                 "not a loadable shared library");
}

TEST(PluginController, WrongAbiVersionIsRejected) {
  ExpectRejected("wrong_abi", Plugin(WRONG_ABI_PLUGIN),
                 "built for plugin ABI version 2, but this tocsim speaks version 1");
}

TEST(PluginController, MissingSymbolIsRejected) {
  ExpectRejected("missing_symbol", Plugin(MISSING_SYMBOL_PLUGIN),
                 "missing symbol tocsim_plugin_compute");
}

TEST(PluginController, CreateReturningNullIsRejected) {
  ExpectRejected("create_fails", Plugin(CREATE_FAILS_PLUGIN), "tocsim_plugin_create returned NULL");
}

TEST(PluginController, NonZeroComputeStatusStopsTheRunAsInternalError) {
  const fs::path dir = TempDir("compute_fails");
  const RunResult r = TocsimRun(WriteWorld(dir, Plugin(COMPUTE_FAILS_PLUGIN)), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("returned status 7 from tocsim_plugin_compute at t = 0.01"),
            std::string::npos)
      << r.err;
  // a run-time stop: the folder holds the run up to the stop and says why
  ExpectStoppedFolder(dir, "returned status 7", -1);
}

// five robots on the directed path 0 -> 1 -> 2 -> 3 -> 4; the plugin relays the tick number;
// `isolated`: the same plugin in its child process, its messages forwarded through it
void ExpectMessagesTravelOneHopPerTick(bool isolated) {
  const fs::path dir = TempDir(isolated ? "messages_isolated" : "messages");
  const fs::path world = dir / "world.yaml";
  std::ofstream(world) << "name: relay-plugin\n"
                       << "robot: " << TOCSIM_SOURCE_DIR << "/models/burger/burger.urdf\n"
                       << "tau_max: 0.05\nduration: 0.02\ndt: 0.001\n"
                       << "reference: {v: 0.2, omega: 0.5}\n"
                       << "graph: {topology: custom, directed: true, pinned: [0], "
                       << "edges: [[0, 1], [1, 2], [2, 3], [3, 4]]}\n"
                       << (isolated ? std::string("controller: {plugin: ") + RELAY_PLUGIN +
                                          ", isolate: true}"
                                    : Plugin(RELAY_PLUGIN))
                       << "\nrobots:\n";
  for (int i = 0; i < 5; ++i)
    std::ofstream(world, std::ios::app) << "  - {x: " << -i << ", y: 0, v: 0, omega: 0}\n";
  const RunResult r = TocsimRun(world, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Trace t = ReadTrace(r.out / "trace.csv");
  const int c_t = t.col("t"), c_robot = t.col("robot"), c_alpha = t.col("alpha");
  int checked = 0;
  for (const auto& row : t.rows) {
    const long k = std::lround(row[c_t] / 0.001);
    const long i = std::lround(row[c_robot]);
    // robot i hears tick k - i at tick k: one tick per hop, nothing before the first arrives
    EXPECT_EQ(row[c_alpha], k >= i ? static_cast<double>(k - i) : -1.0)
        << "robot " << i << " k " << k;
    ++checked;
  }
  EXPECT_EQ(checked, 5 * 21);
}

TEST(PluginController, MessagesTravelOneHopPerTickAlongADirectedPath) {
  ExpectMessagesTravelOneHopPerTick(false);
}

TEST(PluginController, AnIsolatedPluginSendsMessagesThroughItsChildProcess) {
  ExpectMessagesTravelOneHopPerTick(true);
}

TEST(PluginController, MessageSizeOutOfRangeIsRejected) {
  // the old example plugin has no tocsim_plugin_message_size and keeps running (tests above);
  // the host refuses more than TOCSIM_PLUGIN_MAX_MESSAGE doubles
  ExpectRejected("message_too_big", Plugin(HUGE_MESSAGE_PLUGIN),
                 "tocsim_plugin_message_size returned 65");
}

// hardening: what a plugin returns is checked before the clamp, and a plugin that
// crashes, aborts or hangs in its own process stops the run cleanly

std::string Isolated(const char* path, const std::string& extra = "") {
  return std::string("controller: {plugin: ") + path + ", isolate: true" + extra + "}";
}

TEST(IsolatedPlugin, GivesTheSameTraceAsInProcess) {
  const fs::path dir = TempDir("isolated_same");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  const RunResult a = TocsimRun(WriteWorld(dir / "a", Plugin(TIMEOPT_LOCAL_C_PLUGIN)), dir / "a");
  const RunResult b = TocsimRun(WriteWorld(dir / "b", Isolated(TIMEOPT_LOCAL_C_PLUGIN)), dir / "b");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(ReadText(a.out / "trace.csv"), ReadText(b.out / "trace.csv"));
  EXPECT_EQ(ReadSummary(b.out)["law"], "timeopt-local-c");
}

// revision 3 of the ABI: the gyros. One pioneer reversing at 2 N m on Bullet lifts its caster and
// pitches; the plugin logs the pitch rate it is given as alpha, which must be the time derivative
// of the trace's pitch (a central difference: the robot drives straight, so yaw and roll stay 0 and
// the rate about the chassis's lateral axis is d pitch / dt), in process and isolated alike
fs::path WriteGyroWorld(const fs::path& dir, const std::string& controller,
                        const std::string& engine) {
  const fs::path p = dir / "world.yaml";
  std::ofstream(p) << "name: gyro-plugin-test\n"
                   << "robot: " << TOCSIM_SOURCE_DIR << "/models/pioneer/pioneer.urdf\n"
                   << "engine: " << engine << "\n"
                   << "tau_max: 2.0\nduration: 0.3\ndt: 0.001\n"
                   << "reference: {v: -0.5, omega: 0.0}\n"
                   << "graph: {topology: complete, pinned: [0]}\n"
                   << controller << "\n"
                   << "robots:\n  - {x: 0.0, y: 0.0, yaw: 0.0}\n";
  return p;
}

TEST(PluginController, ThePitchRateIsTheDerivativeOfThePitchInTheTrace) {
  const fs::path dir = TempDir("gyro");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  fs::create_directories(dir / "ideal");
  const RunResult a =
      TocsimRun(WriteGyroWorld(dir / "a", Plugin(GYRO_PLUGIN), "bullet"), dir / "a");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const Trace t = ReadTrace(a.out / "trace.csv");
  const int c_alpha = t.col("alpha"), c_pitch = t.col("pitch");
  const double dt = 0.001;
  // up to the caster's landing (the first tick after the top below 0.005 rad): the impact kinks
  // the pitch, which a difference does not follow
  std::size_t top = 0, end = t.rows.size() - 1;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    if (t.rows[k][c_pitch] > t.rows[top][c_pitch]) top = k;
  }
  for (std::size_t k = top; k < t.rows.size(); ++k) {
    if (t.rows[k][c_pitch] < 0.005) {
      end = k;
      break;
    }
  }
  double peak = 0.0, worst = 0.0;
  for (std::size_t k = 1; k < end; ++k) {
    const double rate = (t.rows[k + 1][c_pitch] - t.rows[k - 1][c_pitch]) / (2.0 * dt);
    peak = std::max(peak, std::abs(rate));
    worst = std::max(worst, std::abs(t.rows[k][c_alpha] - rate));
  }
  // the chassis really pitches (the caster lifts); the difference of positions the integrator
  // advanced with end-of-step rates lags the rate by dt pddot / 2 (0.01 rad/s here): 2 % of the
  // peak
  EXPECT_GT(t.rows[top][c_pitch], 0.1);
  EXPECT_GT(peak, 1.0);
  EXPECT_LT(worst, 0.02 * peak) << "peak " << peak;
  // isolated: the same bytes
  const RunResult b =
      TocsimRun(WriteGyroWorld(dir / "b", Isolated(GYRO_PLUGIN), "bullet"), dir / "b");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_TRUE(ReadText(a.out / "trace.csv") == ReadText(b.out / "trace.csv"));
  // the ideal model cannot pitch: the gyro reads 0
  const RunResult flat =
      TocsimRun(WriteGyroWorld(dir / "ideal", Plugin(GYRO_PLUGIN), "ideal"), dir / "ideal");
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  const Trace f = ReadTrace(flat.out / "trace.csv");
  for (const auto& row : f.rows) EXPECT_EQ(row[f.col("alpha")], 0.0);
}

void ExpectCleanStop(const std::string& name, const std::string& controller,
                     const std::string& part) {
  const fs::path dir = TempDir(name);
  const RunResult r = TocsimRun(WriteWorld(dir, controller), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("the plugin 'broken' (isolated) " + part + " at tick 10 (t = 0.01 s)"),
            std::string::npos)
      << r.err;
  ExpectStoppedFolder(dir, part, -1);
}

TEST(IsolatedPlugin, ACrashIsACleanStopNamingThePluginAndTheTick) {
  ExpectCleanStop("isolated_crash", Isolated(CRASHES_PLUGIN),
                  "crashed: killed by signal 11 (Segmentation fault)");
}

TEST(IsolatedPlugin, AnAbortIsACleanStop) {
  ExpectCleanStop("isolated_abort", Isolated(ABORTS_PLUGIN),
                  "crashed: killed by signal 6 (Aborted)");
}

// in the process: the fault jumps out of the plugin's compute and stops the run like any other
// plugin failure, naming the plugin, the tick and the signal
void ExpectInProcessFault(const std::string& name, const char* plugin, const std::string& part) {
  const fs::path dir = TempDir(name);
  const RunResult r = TocsimRun(WriteWorld(dir, Plugin(plugin)), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("crashed in tocsim_plugin_compute at tick 10 (t = 0.01 s) (" + part),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the plugin 'broken'"), std::string::npos) << r.err;
  ExpectStoppedFolder(dir, part, -1);
}

TEST(PluginController, ACrashInTheProcessIsACleanStopNamingThePluginAndTheTick) {
  ExpectInProcessFault("inprocess_crash", CRASHES_PLUGIN, "signal 11, Segmentation fault");
}

TEST(PluginController, AnAbortInTheProcessIsACleanStop) {
  ExpectInProcessFault("inprocess_abort", ABORTS_PLUGIN, "signal 6, Aborted");
}

TEST(PluginController, ANameThatIsNotUtf8IsRefusedBeforeTheRun) {
  ExpectRejected("bad_name", Plugin(BAD_NAME_PLUGIN), "tocsim_plugin_name returned a name");
}

TEST(IsolatedPlugin, AHangMeetsTheDeadline) {
  ExpectCleanStop("isolated_hang", Isolated(HANGS_PLUGIN, ", deadline: 0.2"),
                  "did not answer within the 0.2 s deadline");
}

TEST(IsolatedPlugin, BadValuesAreCheckedInTheChildToo) {
  const fs::path dir = TempDir("isolated_inf");
  const RunResult r = TocsimRun(WriteWorld(dir, Isolated(INF_TORQUE_PLUGIN)), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("returned tauR = +inf for robot 1 at tick 10"), std::string::npos) << r.err;
  ExpectStoppedFolder(dir, "returned tauR = +inf for robot 1", 1);
}

TEST(IsolatedPlugin, LoadErrorsAreTheSameAsInProcess) {
  const fs::path dir = TempDir("isolated_abi");
  const RunResult r = TocsimRun(WriteWorld(dir, Isolated(WRONG_ABI_PLUGIN)), dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("world.yaml:8: error: controller.plugin: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("built for plugin ABI version 2"), std::string::npos) << r.err;
}

TEST(IsolatedPlugin, DeadlineWithoutIsolationIsRefused) {
  const fs::path dir = TempDir("deadline_alone");
  const RunResult r = TocsimRun(WriteWorld(dir, std::string("controller: {plugin: ") +
                                                    TIMEOPT_LOCAL_C_PLUGIN + ", deadline: 1}"),
                                dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("controller.deadline: needs isolate: true"), std::string::npos) << r.err;
}

TEST(IsolatedPlugin, SigtermStopsARunWhosePluginHangs) {
  const fs::path dir = TempDir("isolated_sigterm");
  const fs::path world = WriteWorld(dir, Isolated(HANGS_PLUGIN, ", deadline: 600"));
  const std::string cmd = "timeout --preserve-status -s TERM 2 '" + std::string(TOCSIM_EXE) +
                          "' run '" + world.string() + "' -q --out '" + (dir / "out").string() +
                          "' > /dev/null 2> '" + (dir / "stderr.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << ReadText(dir / "stderr.txt");
  ExpectNothingWritten(dir);
}

// revision 2 of the ABI: poses and the formation (ALGORITHM.md section 9)

// six burgers on a wedge 0.4 m apart, each started up to 0.3 m and 0.4 rad off its slot, with
// speed and pose noise, on the ideal engine; `controller` is the whole controller line
fs::path WriteFormationWorld(const fs::path& dir, const std::string& controller) {
  const fs::path p = dir / "world.yaml";
  std::ofstream(p) << "name: formation-plugin-test\n"
                   << "robot: " << TOCSIM_SOURCE_DIR << "/models/burger/burger.urdf\n"
                   << "engine: ideal\n"
                   << "tau_max: 0.02\n"
                   << "duration: 3.0\n"
                   << "dt: 0.001\n"
                   << "reference: {v: 0.2, omega: 0.3}\n"
                   << "graph: {topology: path, pinned: [0]}\n"
                   << controller << "\n"
                   << "formation: {shape: {kind: wedge, spacing: 0.4}}\n"
                   << "noise: {seed: 5, speed_std: 0.01, pose_std: [0.002, 0.004]}\n"
                   << "robots:\n"
                   << "  - {x: 0.0, y: 0.0, yaw: 0.0}\n"
                   << "  - {x: -0.45, y: 0.40, yaw: 0.3}\n"
                   << "  - {x: -0.15, y: -0.45, yaw: -0.3}\n"
                   << "  - {x: -0.75, y: 0.45, yaw: 0.0}\n"
                   << "  - {x: -0.50, y: -0.80, yaw: 0.4}\n"
                   << "  - {x: -1.05, y: 0.95, yaw: -0.4}\n";
  return p;
}

// summary.json with the law's name replaced by `law`: the one line two runs of the same law
// through different code may differ in
std::string SummaryAs(const fs::path& out, const std::string& law) {
  std::string text = ReadText(out / "summary.json");
  const std::string key = "\"law\": \"";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no law in " << out / "summary.json";
    return text;
  }
  const std::size_t from = at + key.size();
  text.replace(from, text.find('"', from) - from, law);
  return text;
}

// the plugin's run of `world` and the built-in timeopt-local's (--law, which refuses `isolate`,
// so on `builtin_world`, the same world with the plugin in process): the same bytes in trace.csv
// and in summary.json but for the law's name
void ExpectSameBytesAsBuiltin(const fs::path& dir, const fs::path& world,
                              const fs::path& builtin_world, const std::string& plugin_name) {
  const RunResult plugin = TocsimRun(world, dir / "plugin");
  ASSERT_EQ(plugin.exit_code, 0) << plugin.err;
  const RunResult builtin = TocsimRun(builtin_world, dir / "builtin", "--law timeopt-local");
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  EXPECT_EQ(ReadSummary(plugin.out)["law"], plugin_name);
  const std::string trace = ReadText(plugin.out / "trace.csv");
  EXPECT_GT(trace.size(), 1000u);
  EXPECT_TRUE(trace == ReadText(builtin.out / "trace.csv")) << "trace.csv differs";
  EXPECT_EQ(SummaryAs(plugin.out, "timeopt-local"), ReadText(builtin.out / "summary.json"));
}

TEST(FormationPlugin, PlansItsOwnSlotsAndGivesTheBuiltinBytes) {
  const fs::path dir = TempDir("formation_same");
  const fs::path world = WriteFormationWorld(dir, Plugin(FORMATION_PLUGIN));
  ExpectSameBytesAsBuiltin(dir, world, world, "formation-timeopt-local");
  // not a trivial run: the robots started off their slots and the formation closed in
  const nlohmann::json f = ReadSummary(dir / "plugin" / "out")["formation"];
  EXPECT_GT(f["max_error_m"].get<double>(), 0.1) << f;
  EXPECT_LT(f["final_error_m"].get<double>(), f["max_error_m"].get<double>()) << f;
}

TEST(FormationPlugin, IsolatedGivesTheBuiltinBytesToo) {
  const fs::path dir = TempDir("formation_isolated");
  fs::create_directories(dir / "iso");
  ExpectSameBytesAsBuiltin(dir, WriteFormationWorld(dir / "iso", Isolated(FORMATION_PLUGIN)),
                           WriteFormationWorld(dir, Plugin(FORMATION_PLUGIN)),
                           "formation-timeopt-local");
}

TEST(FormationPlugin, RefusesAWorldWithoutAFormation) {
  // has_formation is 0 and offsets NULL: the plugin's create returns NULL
  ExpectRejected("formation_none", Plugin(FORMATION_PLUGIN), "tocsim_plugin_create returned NULL");
}

TEST(FormationPlugin, ARevisionOnePluginGivesItsOldBytes) {
  // the example law built against the frozen revision-1 header reads none of revision 2, so it
  // gives what it gave before: the built-in law's bytes, in process and isolated
  const fs::path dir = TempDir("rev1");
  const fs::path world = WriteWorld(dir, Plugin(TIMEOPT_LOCAL_C_REV1_PLUGIN));
  ExpectSameBytesAsBuiltin(dir / "a", world, world, "timeopt-local-c");
  fs::create_directories(dir / "iso");
  ExpectSameBytesAsBuiltin(dir / "b",
                           WriteWorld(dir / "iso", Isolated(TIMEOPT_LOCAL_C_REV1_PLUGIN)), world,
                           "timeopt-local-c");
  // and the same bytes as the law built against this header
  fs::create_directories(dir / "new");
  const RunResult now =
      TocsimRun(WriteWorld(dir / "new", Plugin(TIMEOPT_LOCAL_C_PLUGIN)), dir / "new");
  ASSERT_EQ(now.exit_code, 0) << now.err;
  EXPECT_TRUE(ReadText(now.out / "trace.csv") ==
              ReadText(dir / "a" / "plugin" / "out" / "trace.csv"));
  EXPECT_EQ(ReadText(now.out / "summary.json"),
            ReadText(dir / "a" / "plugin" / "out" / "summary.json"));
}

// revision 4: a heterogeneous team. The example law reads each robot's c1, c2 and tau_max (in the
// normalised speeds, with wheels that differ) and gives the built-in law's bytes; its copy built
// against the revision-1 header sees one robot for all, and the host still clamps each robot to
// its own limit
TEST(HeterogeneousPlugin, ReadsEachRobotsModelAndGivesTheBuiltinBytes) {
  const fs::path dir = TempDir("hetero");
  const auto world = [&](const fs::path& d, const char* plugin) {
    fs::create_directories(d);
    const fs::path w = WriteWorld(d, Plugin(plugin));
    std::string text = ReadText(w);
    const std::string last = "  - {x: -1.0, y: 1.0, v: 0.22, omega: -0.5}\n";
    text.replace(text.find(last), last.size(),
                 "  - {x: -1.0, y: 1.0, v: 0.22, omega: -0.5, mass_scale: 1.5, tau_max: 0.03,\n"
                 "     wheel_radius_scale: 1.2}\n");
    const std::string second = "v: 0.05, omega: 1.0}";
    text.replace(text.find(second), second.size(),
                 "v: 0.05, omega: 1.0, mass_scale: 0.7, tau_max: 0.08}");
    std::ofstream(w) << text;
    return w;
  };
  const fs::path w = world(dir / "new", TIMEOPT_LOCAL_C_PLUGIN);
  ExpectSameBytesAsBuiltin(dir / "new", w, w, "timeopt-local-c");
  // the old plugin's torques come from the URDF's C and tau_max 0.05: the host's clamp holds
  // robot 3 to its 0.03, and robot 1 never gets its 0.08
  const RunResult old = TocsimRun(world(dir / "old", TIMEOPT_LOCAL_C_REV1_PLUGIN), dir / "old");
  ASSERT_EQ(old.exit_code, 0) << old.err;
  const Trace t = ReadTrace(old.out / "trace.csv");
  const int robot = t.col("robot"), tauR = t.col("tauR"), tauL = t.col("tauL");
  double peak3 = 0.0, peak1 = 0.0;
  for (const std::vector<double>& row : t.rows) {
    const double m = std::max(std::abs(row[tauR]), std::abs(row[tauL]));
    if (row[robot] == 3) peak3 = std::max(peak3, m);
    if (row[robot] == 1) peak1 = std::max(peak1, m);
  }
  EXPECT_EQ(peak3, 0.03);
  EXPECT_GT(peak1, 0.0);
  EXPECT_LE(peak1, 0.05 * (1.0 + 1e-12));  // tau_max / peak * peak: one rounding
}

}  // namespace

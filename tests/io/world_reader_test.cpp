// World file errors: one test per error class, each checking the message and the line.
#include "io/world_reader.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_util.h"

namespace tocsim::io {
namespace {

using testing::TempDir;

// a valid three-robot world; tests break one thing at a time
std::string World(const std::string& extra = "",
                  const std::string& graph = "{topology: complete}") {
  return "name: t\n"                          // line 1
         "robot: robot.urdf\n"                // line 2
         "tau_max: 0.5\n"                     // line 3
         "duration: 1.0\n"                    // line 4
         "dt: 0.001\n"                        // line 5
         "reference: {v: 0.3, omega: 0.2}\n"  // line 6
         "graph: " +
         graph +
         "\n"                                // line 7
         "robots:\n"                         // line 8
         "  - {x: 0, y: 0}\n"                // line 9
         "  - {x: 1, y: 0, v: 0.1}\n"        // line 10
         "  - {x: 2, y: 0, omega: 0.5}\n" +  // line 11
         extra;
}

struct Fixture : ::testing::Test {
  TempDir dir;
  void SetUp() override { dir.Write("robot.urdf", testing::SimpleUrdf()); }
  core::Result<model::World> Load(const std::string& text) {
    return LoadWorld(dir.Write("world.yaml", text));
  }
  // the diagnostic must name the world file and the line, and contain `part`
  void ExpectError(const std::string& text, int line, const std::string& part) {
    auto w = Load(text);
    ASSERT_FALSE(w.ok()) << "expected an error containing: " << part;
    const std::string msg = w.error().ToString();
    EXPECT_EQ(w.error().exit_code(), 2);
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
    EXPECT_EQ(w.error().line, line) << msg;
    EXPECT_NE(msg.find("world.yaml:" + std::to_string(line) + ": error: "), std::string::npos)
        << msg;
  }
};

TEST_F(Fixture, ValidWorldLoads) {
  auto w = Load(World());
  ASSERT_TRUE(w.ok()) << w.error().ToString();
  EXPECT_EQ(w->n_robots(), 3);
  EXPECT_EQ(w->graph.edge_count(), 6);
  EXPECT_DOUBLE_EQ(w->params.b_m, 0.1);
}

TEST_F(Fixture, MissingKey) {
  std::string text = World();
  text.replace(text.find("tau_max: 0.5\n"), 13, "");
  ExpectError(text, 1, "tau_max: missing required key");
}

TEST_F(Fixture, UnknownKeyWithDidYouMean) {
  ExpectError(World("durration: 3\n"), 12, "unknown key (did you mean 'duration'?)");
}

TEST_F(Fixture, UnknownNestedKey) {
  ExpectError(World("noise: {seed: 1, sped_std: 0.1}\n"), 12,
              "noise.sped_std: unknown key (did you mean 'speed_std'?)");
}

TEST_F(Fixture, WrongType) {
  std::string text = World();
  text.replace(text.find("tau_max: 0.5"), 12, "tau_max: [1]");
  ExpectError(text, 3, "tau_max: expected a finite number");
}

TEST_F(Fixture, NonPositiveDt) {
  std::string text = World();
  text.replace(text.find("dt: 0.001"), 9, "dt: 0");
  ExpectError(text, 5, "dt: must be positive");
}

TEST_F(Fixture, NonPositiveDuration) {
  std::string text = World();
  text.replace(text.find("duration: 1.0"), 13, "duration: -2");
  ExpectError(text, 4, "duration: must be positive");
}

TEST_F(Fixture, NonPositiveTauMax) {
  std::string text = World();
  text.replace(text.find("tau_max: 0.5"), 12, "tau_max: 0");
  ExpectError(text, 3, "tau_max: must be positive");
}

TEST_F(Fixture, DtLongerThanDuration) {
  std::string text = World();
  text.replace(text.find("dt: 0.001"), 9, "dt: 2.5");
  ExpectError(text, 5, "dt: dt (2.5 s) is longer than duration (1.0 s)");
}

TEST_F(Fixture, RobotIndexOutOfRange) {
  ExpectError(World("", "{topology: custom, edges: [[0, 1], [1, 7]]}"), 7,
              "graph.edges[1][1]: robot 7 does not exist (the world has 3 robots");
  ExpectError(World("", "{pinned: [3]}"), 7, "graph.pinned[0]: robot 3 does not exist");
}

TEST_F(Fixture, MissingUrdf) {
  std::string text = World();
  text.replace(text.find("robot: robot.urdf"), 17, "robot: nowhere.urdf");
  ExpectError(text, 2, "robot: the URDF 'nowhere.urdf' does not exist");
}

TEST_F(Fixture, UrdfWithoutTwoWheelJoints) {
  std::string urdf = testing::SimpleUrdf();
  urdf.replace(urdf.find("right_wheel_joint"), 17, "rear_wheel_joint");
  dir.Write("one_wheel.urdf", urdf);
  std::string text = World();
  text.replace(text.find("robot: robot.urdf"), 17, "robot: one_wheel.urdf");
  auto w = Load(text);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().ToString().find("one_wheel.urdf"), std::string::npos);
  EXPECT_NE(w.error().ToString().find("cannot find the right wheel joint"), std::string::npos)
      << w.error().ToString();
  EXPECT_EQ(w.error().exit_code(), 2);
}

// found by fuzz_world_reader: a robot path the OS refuses (a name over 255 bytes: ENAMETOOLONG)
// made std::filesystem throw instead of the usual "does not exist" (exit 2, the world's line)
TEST_F(Fixture, RobotPathTheOsRefusesIsBadInput) {
  std::string text = World();
  text.replace(text.find("robot.urdf"), 10, std::string(300, 'x') + "/robot.urdf");
  ExpectError(text, 2, "does not exist or is not a file");
}

TEST_F(Fixture, NamedWheelJointMissingPointsAtTheWorld) {
  ExpectError(World("wheels: {left_joint: left_wheel_joint, right_joint: rightwheel}\n"), 2,
              "wheels.right_joint: the URDF has no joint named 'rightwheel'");
}

TEST_F(Fixture, UnreachableRobotsAreNamed) {
  // a directed path 0 -> 1 with robot 2 cut off: consensus is impossible (Theorem 1)
  ExpectError(World("", "{topology: path, directed: true, remove: [[1, 2]]}"), 7,
              "consensus is impossible: robot(s) 2 cannot be reached from a pinned robot");
}

TEST_F(Fixture, BadChoiceSuggestsTheNearest) {
  ExpectError(
      World("", "{topology: rnig}"), 7,
      "unknown topology 'rnig'; topologies: complete, ring, path, star, custom (did you mean "
      "'ring'?)");
}

TEST_F(Fixture, YamlSyntaxErrorHasALine) {
  ExpectError(World("controller: {law: timeopt\n"), 13, "YAML syntax");
}

TEST_F(Fixture, RemovedUndirectedEdgesGoBothWays) {
  auto w = Load(World("", "{topology: complete, remove: [[2, 0]]}"));
  ASSERT_TRUE(w.ok()) << w.error().ToString();
  EXPECT_EQ(w->graph.edge_count(), 4);
  for (int j : w->graph.in_neighbors(0)) EXPECT_NE(j, 2);
  for (int j : w->graph.in_neighbors(2)) EXPECT_NE(j, 0);
}

// removing an edge the graph does not have is a mistake (a wrong index or direction), not a no-op
TEST_F(Fixture, RemovingAnAbsentEdgeIsRefused) {
  ExpectError(World("", "{topology: path, remove: [[0, 1], [0, 2]]}"), 7,
              "graph.remove[1]: [0, 2] is not an edge of the path graph of 3 robots");
  // directed: only the direction the graph has
  ExpectError(World("", "{topology: path, directed: true, remove: [[1, 0]]}"), 7,
              "graph.remove[0]: [1, 0] is not an edge of the path graph of 3 robots");
}

TEST_F(Fixture, RobotGridGeneratesSpreadVelocities) {
  std::string text = World();
  text = text.substr(0, text.find("robots:")) +
         "robots: {count: 5, columns: 2, spacing: 0.5, v: [0, 0.4]}\n";
  auto w = Load(text);
  ASSERT_TRUE(w.ok()) << w.error().ToString();
  ASSERT_EQ(w->spec.robots.size(), 5u);
  EXPECT_DOUBLE_EQ(w->spec.robots[3].x_m, 0.5);
  EXPECT_DOUBLE_EQ(w->spec.robots[3].y_m, -0.5);
  EXPECT_DOUBLE_EQ(w->spec.robots[4].v_mps, 0.4);
  EXPECT_DOUBLE_EQ(w->spec.robots[2].v_mps, 0.2);
}

TEST_F(Fixture, DuplicateKey) { ExpectError(World("dt: 0.002\n"), 12, "dt: duplicate key"); }

TEST_F(Fixture, IntegerOutOfRange) {
  // 2^32 would wrap to 0 in an int and divide by zero in the trace writer
  ExpectError(World("log_every: 4294967296\n"), 12, "log_every: must be between 1 and");
}

TEST_F(Fixture, TooManyTicks) {
  std::string text = World();
  text.replace(text.find("dt: 0.001"), 9, "dt: 1e-300");
  ExpectError(text, 5, "dt: duration / dt is");
}

TEST_F(Fixture, CompleteGraphTooLargeForMemory) {
  std::string text = World();
  text = text.substr(0, text.find("robots:")) + "robots: {count: 20000}\n";
  ExpectError(text, 7, "a complete graph of 20000 robots");
}

TEST_F(Fixture, NameCannotLeaveTheRunsFolder) {
  std::string text = World();
  text.replace(text.find("name: t"), 7, "name: ../../x");
  ExpectError(text, 1, "name: '../../x' is used as a folder name");
}

TEST_F(Fixture, ReferenceScheduleMustStartAtZeroAndIncrease) {
  std::string text = World();
  text.replace(text.find("reference: {v: 0.3, omega: 0.2}"), 31,
               "reference: [{t: 0, v: 0.1, omega: 0}, {t: 0, v: 0.2, omega: 0}]");
  ExpectError(text, 6, "reference[1].t: segment times must increase");
}

}  // namespace
}  // namespace tocsim::io

namespace tocsim::io {
namespace {

// hardening: the text and the values at the boundary

TEST_F(Fixture, Latin1NameIsRefusedWithTheLine) {
  std::string text = World();
  text.replace(0, 8, "name: caf\xE9\n");
  ExpectError(text, 1, "invalid UTF-8 (byte 0xE9 at column 10)");
}

TEST_F(Fixture, SecondDocumentIsRefused) {
  ExpectError(World() + "---\nname: other\n", 12, "a second YAML document");
  // a leading marker and a comment after the only document are fine
  EXPECT_TRUE(Load("---\n" + World() + "# end\n").ok());
}

TEST_F(Fixture, InputThatHangsYamlCppLoadAllIsRefused) {
  // found by tests/fuzz (scripts/fuzz.sh): yaml-cpp 0.7's LoadAll never returns on this
  auto w = Load(",star");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().exit_code(), 2);
}

TEST_F(Fixture, DeepNestingSaysSo) {
  std::string deep = "x: ";
  for (int k = 0; k < 10000; ++k) deep += "[";
  // yaml-cpp's own guard stops the parse (where it noticed, at the end of the line)
  auto w = Load(World() + deep + "\n");
  ASSERT_FALSE(w.ok());
  EXPECT_GE(w.error().line, 12);
  EXPECT_NE(w.error().ToString().find("nested more than 64 deep"), std::string::npos)
      << w.error().ToString();
  ExpectError(World("graph2: " + std::string(100, '[') + std::string(100, ']') + "\n"), 12,
              "nested more than 64 deep");
}

TEST_F(Fixture, AliasBombIsRefused) {
  std::string text = World() + "x0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int k = 1; k < 9; ++k) {
    text += 'x';  // appended: "x" + std::string&& trips GCC 12's false -Wrestrict
    text += std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int j = 0; j < 10; ++j) text += std::string(j ? ", " : "") + "*a" + std::to_string(k - 1);
    text += "]\n";
  }
  auto w = Load(text);
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().ToString().find("aliases"), std::string::npos) << w.error().ToString();
}

TEST_F(Fixture, ControlCharacterInNameIsRefused) {
  std::string text = World();
  text.replace(0, 8, "name: \"a\\nb\"\n");
  ExpectError(text, 1, "name: holds a control character");
}

TEST_F(Fixture, HugeGridSpacingIsBadInput) {
  std::string text = World();
  text.replace(text.find("robots:\n"), std::string::npos, "robots: {count: 4, spacing: 1e308}\n");
  ExpectError(text, 8, "farther than 1000000 m from the origin");
}

TEST_F(Fixture, HugeSpeedIsBadInput) {
  std::string text = World();
  text.replace(text.find("{v: 0.3, omega: 0.2}"), 20, "{v: 1e308, omega: 0.2}");
  auto w = Load(text);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().exit_code(), 2);
  EXPECT_NE(w.error().ToString().find("reference: v 1e+308 m/s"), std::string::npos)
      << w.error().ToString();
}

TEST_F(Fixture, DurationNotAWholeNumberOfTicksSaysSo) {
  std::string text = World();
  text.replace(text.find("duration: 1.0"), 13, "duration: 0.2005");
  ExpectError(text, 4,
              "duration: duration 0.2005 s is 200.5 ticks of dt 0.001 s, not a whole number");
}

TEST_F(Fixture, HugeOrInfiniteGainIsBadInput) {
  ExpectError(World("controller: {gain: 1e300}\n"), 12, "controller.gain: must be at most 1e9");
  ExpectError(World("controller: {gain: .inf}\n"), 12, "controller.gain: expected a finite number");
}

TEST_F(Fixture, WorldFileThatIsADeviceIsRefused) {
  auto w = LoadWorld("/dev/zero");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().exit_code(), 2);
  EXPECT_NE(w.error().ToString().find("/dev/zero: error: the world file is a device"),
            std::string::npos)
      << w.error().ToString();
}

TEST_F(Fixture, Latin1InTheUrdfIsRefusedNamingTheUrdf) {
  std::string urdf = testing::SimpleUrdf();
  urdf.replace(urdf.find("left_wheel_joint"), 16,
               "left_wh\xEB"
               "el_joint");
  dir.Write("robot.urdf", urdf);
  auto w = Load(World());
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().exit_code(), 2);
  EXPECT_NE(w.error().ToString().find("robot.urdf:7: error: invalid UTF-8"), std::string::npos)
      << w.error().ToString();
}

// formation (docs/ALGORITHM.md section 9): every refusal names the key and its line
TEST_F(Fixture, FormationShapeOfTheWrongLength) {
  ExpectError(World("formation:\n  shape: [[0, 0], [-1, 0]]\n"), 13,
              "formation.shape: gives 2 offsets for 3 robots");
}

TEST_F(Fixture, FormationOffsetThatIsNotFinite) {
  ExpectError(World("formation:\n  shape: [[0, 0], [-1, .nan], [-2, 0]]\n"), 13,
              "formation.shape[1][1]: expected a finite number");
}

TEST_F(Fixture, FormationSlotsCloserThanTheWheelTrack) {
  // the simple robot's track is 2 b = 0.2 m
  ExpectError(World("formation:\n  shape: [[0, 0], [-0.1, 0], [-1, 0]]\n"), 13,
              "formation.shape: the slots of robots 0 and 1 are 0.1 m apart, closer than the "
              "robot's wheel track (0.2 m)");
}

TEST_F(Fixture, FormationGainOutOfRange) {
  ExpectError(World("formation: {shape: {kind: line}, bandwidth: 0}\n"), 12,
              "formation.bandwidth: must be positive");
  ExpectError(World("formation: {shape: {kind: line}, damping: -1}\n"), 12,
              "formation.damping: must be positive");
}

TEST_F(Fixture, FormationUnknownShapeKind) {
  ExpectError(World("formation: {shape: {kind: wedgee}}\n"), 12,
              "unknown shape 'wedgee'; shapes: line, column, wedge, circle, grid (did you mean "
              "'wedge'?)");
}

// a misspelt kind is named as such, not as a columns error
TEST_F(Fixture, FormationMisspeltKindWithColumnsIsTheKindsError) {
  ExpectError(
      World("formation: {shape: {kind: gird, columns: 3}}\n"), 12,
      "formation.shape.kind: unknown shape 'gird'; shapes: line, column, wedge, circle, grid "
      "(did you mean 'grid'?)");
}

// law and plugin together: that is the error, whatever the law's name
TEST_F(Fixture, LawAndPluginTogetherIsTheError) {
  ExpectError(World("controller: {law: timeop, plugin: libmy_law.so}\n"), 12,
              "controller.law: give either law or plugin, not both");
}

TEST_F(Fixture, FormationColumnsOnlyForAGrid) {
  ExpectError(World("formation: {shape: {kind: line, columns: 2}}\n"), 12,
              "formation.shape.columns: applies only to kind: grid");
}

TEST_F(Fixture, FormationStartsAtTheSlots) {
  auto w =
      Load(World("formation: {shape: {kind: column, spacing: 0.5}, start: slots,\n"
                 "            origin: {x: 1, y: 2, yaw: 0.5}}\n"));
  ASSERT_TRUE(w.ok()) << w.error().ToString();
  // robot 2 sits one metre behind the leader along its heading, moving like a point of its body
  const model::InitialState& r = w->spec.robots[2];
  EXPECT_NEAR(r.x_m, 1.0 - std::cos(0.5), 1e-15);
  EXPECT_NEAR(r.y_m, 2.0 - std::sin(0.5), 1e-15);
  EXPECT_NEAR(r.yaw_rad, 0.5 + std::atan2(0.2 * -1.0, 0.3), 1e-15);
  EXPECT_NEAR(r.v_mps, std::hypot(0.3, 0.2), 1e-15);
  EXPECT_DOUBLE_EQ(r.omega_radps, 0.2);
}

TEST_F(Fixture, PoseNoiseIsAPairOfStandardDeviations) {
  ExpectError(World("noise: {pose_std: 0.01}\n"), 12,
              "noise.pose_std: expected [position std (m), heading std (rad)]");
  ExpectError(World("noise: {pose_std: [0.01, -0.1]}\n"), 12,
              "noise.pose_std: must not be negative");
  auto w = Load(World("noise: {pose_std: [0.01, 0.02]}\n"));
  ASSERT_TRUE(w.ok()) << w.error().ToString();
  EXPECT_EQ(w->spec.noise.pose_std_rad, 0.02);
}

}  // namespace
}  // namespace tocsim::io

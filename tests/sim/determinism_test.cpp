// Same world and seed, same trace bytes and the same state on every tick (hashed in process); and
// every shipped model and world loads and runs.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include "io/world_reader.h"
#include "sim_fixtures.h"

namespace tocsim::sim {
namespace {

std::string RunToTrace(const std::string& world_path, const std::filesystem::path& out,
                       const std::string& duration = "0.5") {
  const std::string cmd = std::string(TOCSIM_BINARY) + " run " + world_path + " --quiet --out " +
                          out.string() + " --duration " + duration + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return testing::ReadFile(out / "trace.csv");
}

TEST(Determinism, SameWorldAndSeedGiveTheSameTraceBytes) {
  testing::TempDir dir;
  const std::string world = dir.Write("noisy.yaml", R"(name: noisy
robot: )" + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                                                        R"(
tau_max: 0.05
duration: 1.0
dt: 0.001
reference: {v: 0.2, omega: 0.5}
controller: {law: timeopt}
noise: {seed: 42, speed_std: 0.02, torque_std: 0.001}
robots:
  - {x: 0, y: 0}
  - {x: 1, y: 0, v: 0.1, omega: 1.0}
  - {x: 2, y: 0, v: -0.1, omega: -1.0}
)");
  const std::string a = RunToTrace(world, dir.path() / "a");
  const std::string b = RunToTrace(world, dir.path() / "b");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(testing::ReadFile(dir.path() / "a/summary.json"),
            testing::ReadFile(dir.path() / "b/summary.json"));
}

// FNV-1a, 64 bits, continued from `h` (its offset basis for a fresh hash)
constexpr std::uint64_t kFnvBasis = 0xcbf29ce484222325ull;
std::uint64_t Fnv1a(std::string_view bytes, std::uint64_t h = kFnvBasis) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// FNV-1a over the bytes of every robot's true state (pose, height, roll, pitch, body and wheel
/// speeds, slip) and the applied torques, tick by tick: Box2D's determinism test, in process, so
/// it pins the simulation itself and not the trace format.
class StateHash final : public model::TickObserver {
 public:
  void OnTick(const model::TickView& v) override {
    for (const model::RobotSample& s : v.robots) {
      for (const double d : {s.x_m, s.y_m, s.yaw_rad, s.z_m, s.roll_rad, s.pitch_rad, s.v_mps,
                             s.omega_radps, s.q[0], s.q[1], s.slip_mps[0], s.slip_mps[1]}) {
        Mix(d);
      }
    }
    for (const Eigen::Vector2d& t : v.tau) {
      Mix(t[0]);
      Mix(t[1]);
    }
    ++ticks_;
  }
  std::uint64_t hash() const { return hash_; }
  std::int64_t ticks() const { return ticks_; }

 private:
  void Mix(double d) {
    char bytes[sizeof d];
    std::memcpy(bytes, &d, sizeof d);
    hash_ = Fnv1a(std::string_view(bytes, sizeof d), hash_);
  }
  std::uint64_t hash_ = kFnvBasis;
  std::int64_t ticks_ = 0;
};

/// Loads `world` (a path under the repository) with `overrides`, runs it in process on its engine
/// with `threads` and returns the state hash of every tick.
StateHash HashRun(const std::string& world, const model::WorldOverrides& overrides,
                  int threads = 1) {
  StateHash hash;
  auto w = io::LoadWorld((testing::SourceDir() / world).string(), overrides);
  if (!w) {
    ADD_FAILURE() << w.error().ToString();
    return hash;
  }
  auto engine = factory::MakeEngine(*w, w->spec.engine, engine::EngineOptions{.threads = threads});
  auto controller = factory::MakeController(*w);
  if (!engine || !controller) {
    ADD_FAILURE() << "cannot build the engine or the controller of " << world;
    return hash;
  }
  SimOptions options;
  options.observers.push_back(&hash);
  auto summary = Simulate(*w, **engine, **controller, options);
  if (!summary) ADD_FAILURE() << summary.error().ToString();
  return hash;
}

TEST(Determinism, GoldenHashOfThePaperNoiseWorld) {
  // the figure-9 world (noise on) for 0.3 s: any change to the law, the ZOH update, the noise
  // stream or its draw order, or the trace format changes these bytes. If a change is meant to,
  // re-pin the hash and say why in the commit.
  constexpr std::uint64_t kGolden = 0xdb590b1a2eb6b49aull;  // z, roll, pitch columns
  testing::TempDir dir;
  const std::string trace = RunToTrace(
      (testing::SourceDir() / "worlds/paper/fig9_noise.yaml").string(), dir.path() / "g", "0.3");
  EXPECT_EQ(Fnv1a(trace), kGolden) << "trace of " << trace.size() << " bytes";
}

// The golden state hashes below pin this build's bit-exact simulation: the same source built by
// the same compiler, flags and Bullet gives the same doubles on every tick. They change
// legitimately when the physics, the law or the noise stream changes on purpose, or with another
// compiler or libm (floating-point contraction, sin/cos last bits) or another Bullet version (the
// rigid-body hash only). To update: run `build/tests/sim/sim_test --gtest_filter='Determinism.*'`,
// copy the hash the failure prints, and say in the commit message why it moved.

TEST(Determinism, GoldenStateHashOnTheIdealEngine) {
  // the figure-9 world (speed and torque noise on) for 0.3 s on the paper's model
  constexpr std::uint64_t kGolden = 0xe352dbe474893aa3ull;
  const StateHash h = HashRun("worlds/paper/fig9_noise.yaml", {{"duration", "0.3"}});
  EXPECT_EQ(h.ticks(), 301);
  EXPECT_EQ(h.hash(), kGolden) << std::hex << "0x" << h.hash();
}

TEST(Determinism, GoldenStateHashOnBullet) {
  // the README's six robots for 0.3 s on rigid bodies
  constexpr std::uint64_t kGolden = 0x4cac0df76942bf97ull;
  const StateHash h =
      HashRun("worlds/six_robots.yaml", {{"engine", "bullet"}, {"duration", "0.3"}});
  EXPECT_EQ(h.ticks(), 301);
  EXPECT_EQ(h.hash(), kGolden) << std::hex << "0x" << h.hash();
}

TEST(Determinism, BulletStateHashDoesNotDependOnTheThreadCount) {
  // six robots 0.5 m apart are six islands, stepped by one thread or shared by two
  const model::WorldOverrides bullet = {{"engine", "bullet"}, {"duration", "0.2"}};
  const StateHash one = HashRun("worlds/six_robots.yaml", bullet, 1);
  const StateHash two = HashRun("worlds/six_robots.yaml", bullet, 2);
  EXPECT_EQ(one.ticks(), 201);
  EXPECT_EQ(one.hash(), two.hash());
}

TEST(Interrupt, SigtermStopsTheRunAndLeavesNoFiles) {
  testing::TempDir dir;
  const std::string world = dir.Write("long.yaml", R"(name: long
robot: )" + (testing::SourceDir() / "models/burger/burger.urdf").string() +
                                                       R"(
tau_max: 0.02
duration: 100000
dt: 0.001
reference: {v: 0.2, omega: 0.5}
graph: {topology: ring}
robots: {count: 200, v: [0, 0.2]}
)");
  const std::filesystem::path out = dir.path() / "out";
  // a run of hours, sent SIGTERM once it has started writing (a fixed delay could land before
  // main installs its handler on a loaded machine): exit 1 and no folder
  const pid_t pid =
      testing::Spawn(std::string(TOCSIM_BINARY) + " run " + world + " -q --out " + out.string());
  ASSERT_TRUE(testing::WaitFor([&] { return testing::HasStaging(dir.path()); }));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  int files = 0;
  if (std::filesystem::exists(out)) {
    for (const auto& e : std::filesystem::directory_iterator(out)) {
      ADD_FAILURE() << "left behind: " << e.path();
      ++files;
    }
  }
  EXPECT_EQ(files, 0);
}

TEST(Smoke, EveryShippedWorldLoadsAndRunsBrieflyWithoutNaN) {
  int worlds = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(testing::SourceDir() / "worlds")) {
    if (entry.path().extension() != ".yaml" || testing::IsSweepOrManifest(entry.path())) continue;
    auto w = io::LoadWorld(entry.path().string());
    ASSERT_TRUE(w.ok()) << w.error().ToString();
    if (!w->spec.controller.plugin_path.empty()) continue;  // plugins are tested on their own
    model::World world = *w;
    world.spec.duration_s = std::min(world.spec.duration_s, 0.2);
    Recorder rec;
    const model::RunSummary s = RunIdeal(world, &rec);
    EXPECT_TRUE(std::isfinite(s.final_error)) << entry.path();
    ++worlds;
  }
  EXPECT_GE(worlds, 1);
}

}  // namespace
}  // namespace tocsim::sim

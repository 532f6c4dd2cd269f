#include "app/run_pipeline.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

#include "io/world_reader.h"

namespace tocsim::app {

namespace {

// the shortest text that reads back as the same double, so world.yaml shows 0.1, not 0.1000...01
std::string ShortestText(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

// a spelled flag: errors about its key name the flag, as they did before --set existed
model::WorldOverride Spelled(const char* flag, const char* key, std::string value) {
  model::WorldOverride o;
  o.key = key;
  o.value = std::move(value);
  o.origin_key = flag;
  return o;
}

}  // namespace

core::Result<model::WorldOverrides> ToWorldOverrides(const RunOverrides& r) {
  model::WorldOverrides out;
  if (r.law) {
    // a law given on the command line replaces a plugin named in the file
    model::WorldOverride drop = Spelled("--law", "controller.plugin", "");
    drop.erase = true;
    out.push_back(drop);
    out.push_back(Spelled("--law", "controller.law", *r.law));
  }
  if (r.gain) out.push_back(Spelled("--gain", "controller.gain", *r.gain));
  if (r.alpha_max) out.push_back(Spelled("--alpha-max", "controller.alpha_max", *r.alpha_max));
  if (r.engine) out.push_back(Spelled("--engine", "engine", *r.engine));
  if (r.duration_s) out.push_back(Spelled("--duration", "duration", ShortestText(*r.duration_s)));
  if (r.dt_s) out.push_back(Spelled("--dt", "dt", ShortestText(*r.dt_s)));
  if (r.seed) out.push_back(Spelled("--seed", "noise.seed", std::to_string(*r.seed)));
  if (r.log_every) out.push_back(Spelled("--log-every", "log_every", std::to_string(*r.log_every)));
  if (r.wheel_inertia) {
    out.push_back(
        Spelled("--wheel-inertia", "model.wheel_inertia", *r.wheel_inertia ? "true" : "false"));
  }
  for (const std::string& kv : r.set) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      return core::BadInput(
          "--set " + kv, 0, "",
          "expected KEY=VALUE, such as --set tau_max=0.1 or --set 'graph.pinned=[0, 2]'");
    }
    out.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return out;
}

core::Result<model::World> LoadWorldWithOverrides(const std::string& path, const RunOverrides& o) {
  auto patches = ToWorldOverrides(o);
  if (!patches) return patches.error();
  return io::LoadWorld(path, *patches);
}

void AddSetOption(CLI::App* cmd, std::vector<std::string>* set) {
  cmd->add_option(
         "--set", *set,
         "Override a world key before the world is checked: KEY=VALUE, KEY a dotted path "
         "(tau_max, graph.topology, robots[2].x), VALUE read as YAML ('graph.pinned=[0, 2]'); "
         "repeatable, applied in order after the other flags")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_exit_when_idle{false};

std::filesystem::path DefaultOutDir(const model::World& world) {
  return std::filesystem::path("runs") / world.spec.name;
}

int Report(const core::Diagnostic& d) {
  std::fprintf(stderr, "%s\n", d.ToString().c_str());
  return d.exit_code();
}

core::Result<model::RunSummary> RunWorld(const model::World& world, const RunRequest& request) {
  run::RunRequest r = request;
  if (r.stop == nullptr) r.stop = &g_interrupted;
  return run::RunWorld(world, r);
}

}  // namespace tocsim::app

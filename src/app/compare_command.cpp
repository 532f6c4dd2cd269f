// `tocsim compare WORLD.yaml`: the same world and law on the ideal model, the ideal model with
// wheel spin inertia, and Bullet; how far apart they end up.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/progress.h"
#include "app/run_pipeline.h"
#include "core/atomic_file.h"
#include "io/run_folder.h"
#include "io/trace_writer.h"
#include "io/world_reader.h"
#include "model/engine_kind.h"
#include "model/law.h"

namespace tocsim::app {
namespace {

struct CompareArgs {
  std::string world, law, out;
  double duration = 0, dt = 0;
  bool quiet = false;
  std::vector<std::string> set;
};

/// One engine's per-tick state of every robot: wheel speeds, position and slip.
class Recorder final : public model::TickObserver {
 public:
  struct Row {
    double wR, wL, x, y, slipR, slipL;
  };
  void OnTick(const model::TickView& view) override {
    if (n_ == 0) n_ = static_cast<int>(view.robots.size());
    t_.push_back(view.t_s);
    for (const model::RobotSample& s : view.robots) {
      rows_.push_back({s.q[0], s.q[1], s.x_m, s.y_m, s.slip_mps[0], s.slip_mps[1]});
    }
  }
  std::size_t ticks() const { return t_.size(); }
  double t(std::size_t k) const { return t_[k]; }
  const Row& at(std::size_t k, int robot) const { return rows_[k * n_ + robot]; }
  int n() const { return n_; }

 private:
  int n_ = 0;
  std::vector<double> t_;
  std::vector<Row> rows_;
};

/// Wheel-speed and pose differences of `b` against `a` over the whole run.
struct Difference {
  double wheel_rms_rel = 0.0;  ///< RMS of wb - wa over ticks, robots and wheels, / E0
  double wheel_max_rel = 0.0;  ///< max |wb - wa| / E0
  double pose_max_m = 0.0;     ///< max distance between the two positions of a robot
};

Difference Diff(const Recorder& a, const Recorder& b, double E0) {
  Difference d;
  double sq = 0.0;
  std::size_t count = 0;
  const std::size_t ticks = std::min(a.ticks(), b.ticks());
  for (std::size_t k = 0; k < ticks; ++k) {
    for (int i = 0; i < a.n(); ++i) {
      const Recorder::Row& ra = a.at(k, i);
      const Recorder::Row& rb = b.at(k, i);
      for (const double e : {rb.wR - ra.wR, rb.wL - ra.wL}) {
        sq += e * e;
        d.wheel_max_rel = std::max(d.wheel_max_rel, std::abs(e));
        ++count;
      }
      d.pose_max_m = std::max(d.pose_max_m, std::hypot(rb.x - ra.x, rb.y - ra.y));
    }
  }
  const double scale = E0 > 0.0 ? E0 : 1.0;
  d.wheel_rms_rel = count ? std::sqrt(sq / static_cast<double>(count)) / scale : 0.0;
  d.wheel_max_rel /= scale;
  return d;
}

nlohmann::json OrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::optional<double> Ratio(const std::optional<double>& num, const std::optional<double>& den) {
  if (!num || !den || !(*den > 0.0)) return std::nullopt;
  return *num / *den;
}

nlohmann::ordered_json DiffJson(const Difference& d) {
  return {{"wheel_speed_rms_rel_E0", d.wheel_rms_rel},
          {"wheel_speed_max_rel_E0", d.wheel_max_rel},
          {"pose_divergence_max_m", d.pose_max_m}};
}

constexpr std::size_t kVariants = model::kCompareVariants.size();
static_assert(model::kCompareVariants.back().engine == model::EngineKind::kBullet,
              "compare.csv ends with the slip of the last variant, the rigid-body one");

// compare.csv's header: t, robot, each variant's wR, wL, x, y, then the rigid body's slip
std::string CompareCsvHeader() {
  std::string out = "t,robot";
  for (const model::EngineVariant& v : model::kCompareVariants) {
    for (const char* column : {"wR_", "wL_", "x_", "y_"})
      out += "," + (column + std::string(v.name));
  }
  const std::string rigid(model::kCompareVariants.back().name);
  return out + ",slipR_" + rigid + ",slipL_" + rigid + "\n";
}

// compare.csv: t, robot, then each engine's wR, wL, x, y side by side, then Bullet's slip
std::string CompareCsv(const Recorder& ideal, const Recorder& ideal_iw, const Recorder& bullet) {
  std::string out = CompareCsvHeader();
  const std::size_t ticks = std::min({ideal.ticks(), ideal_iw.ticks(), bullet.ticks()});
  for (std::size_t k = 0; k < ticks; ++k) {
    for (int i = 0; i < ideal.n(); ++i) {
      io::AppendNumber(&out, ideal.t(k));
      out += ',';
      out += std::to_string(i);
      for (const Recorder* r : {&ideal, &ideal_iw, &bullet}) {
        const Recorder::Row& row = r->at(k, i);
        for (const double v : {row.wR, row.wL, row.x, row.y}) {
          out += ',';
          io::AppendNumber(&out, v);
        }
      }
      const Recorder::Row& b = bullet.at(k, i);
      for (const double v : {b.slipR, b.slipL}) {
        out += ',';
        io::AppendNumber(&out, v);
      }
      out += '\n';
    }
  }
  return out;
}

int RunCompare(const CompareArgs& args, const RunOverrides& o) {
  auto base = LoadWorldWithOverrides(args.world, o);
  if (!base) return Report(base.error());
  const std::filesystem::path out =
      args.out.empty() ? std::filesystem::path("runs") / (base->spec.name + "-compare")
                       : std::filesystem::path(args.out);

  // one run of the world and law per variant: ideal, ideal with wheel inertia, Bullet
  const bool world_iw = base->spec.wheel_inertia;
  Recorder recorders[kVariants];
  model::RunSummary summaries[kVariants];
  for (std::size_t v = 0; v < kVariants; ++v) {
    const model::EngineVariant& variant = model::kCompareVariants[v];
    const bool iw = variant.wheel_inertia == model::WheelInertia::kAsTheWorld
                        ? world_iw
                        : variant.wheel_inertia == model::WheelInertia::kOn;
    // each variant is read with its engine as an override, so its world.yaml is the world that ran
    auto patches = ToWorldOverrides(o);
    if (!patches) return Report(patches.error());
    patches->emplace_back("engine", std::string(model::EngineName(variant.engine)));
    patches->emplace_back("model.wheel_inertia", iw ? "true" : "false");
    auto world = io::LoadWorld(args.world, *patches);
    if (!world) return Report(world.error());
    RunRequest req;
    req.out_dir = out / variant.name;
    req.quiet = args.quiet;
    req.extra_observers.push_back(&recorders[v]);
    auto summary = RunWorld(*world, req);
    if (!summary) return Report(summary.error());
    PrintWarnings(summary->warnings, std::string(variant.name));
    summaries[v] = *summary;
  }
  const model::RunSummary& si = summaries[0];
  const model::RunSummary& siw = summaries[1];
  const model::RunSummary& sb = summaries[2];
  const double E0 = si.E0;
  const Difference vs_ideal = Diff(recorders[0], recorders[2], E0);
  const Difference vs_ideal_iw = Diff(recorders[1], recorders[2], E0);

  nlohmann::ordered_json j;
  j["world"] = si.world;
  j["law"] = si.law;
  j["n_robots"] = si.n_robots;
  j["dt"] = si.dt_s;
  j["duration"] = si.duration_s;
  j["tau_max"] = si.tau_max_Nm;
  j["E0"] = E0;
  j["lower_bound"] = si.lower_bound_s;
  j["convergence_time"] = {{"ideal", OrNull(si.convergence_time_s)},
                           {"ideal_iw", OrNull(siw.convergence_time_s)},
                           {"bullet", OrNull(sb.convergence_time_s)}};
  j["convergence_ratio"] = {
      {"bullet_over_ideal", OrNull(Ratio(sb.convergence_time_s, si.convergence_time_s))},
      {"bullet_over_ideal_iw", OrNull(Ratio(sb.convergence_time_s, siw.convergence_time_s))}};
  j["bullet_vs_ideal"] = DiffJson(vs_ideal);
  j["bullet_vs_ideal_iw"] = DiffJson(vs_ideal_iw);
  j["slip_max"] = sb.slip_max_mps;
  j["slip_rms"] = sb.slip_rms_mps;
  j["bullet_controller_knows_Iw"] = world_iw;
  if (auto s = core::WriteFileAtomically(io::In(out, io::kCompareJsonFile), j.dump(2) + "\n"); !s) {
    return Report(s.error());
  }
  if (auto s = core::WriteFileAtomically(io::In(out, io::kCompareCsvFile),
                                         CompareCsv(recorders[0], recorders[1], recorders[2]));
      !s) {
    return Report(s.error());
  }

  const auto opt = [](const std::optional<double>& v) {
    char buf[32];
    if (!v) return std::string("none");
    std::snprintf(buf, sizeof(buf), "%.4f", *v);
    return std::string(buf);
  };
  std::printf("%s  law %s  robots %d\n", si.world.c_str(), si.law.c_str(), si.n_robots);
  std::printf("  t_c ideal / ideal+Iw / bullet   %s / %s / %s s\n",
              opt(si.convergence_time_s).c_str(), opt(siw.convergence_time_s).c_str(),
              opt(sb.convergence_time_s).c_str());
  std::printf("  bullet / ideal, / ideal+Iw      %s, %s\n",
              opt(Ratio(sb.convergence_time_s, si.convergence_time_s)).c_str(),
              opt(Ratio(sb.convergence_time_s, siw.convergence_time_s)).c_str());
  std::printf("  wheel-speed diff rms / max      %.4g / %.4g of E0 (vs ideal+Iw)\n",
              vs_ideal_iw.wheel_rms_rel, vs_ideal_iw.wheel_max_rel);
  std::printf("  pose divergence max             %.4g m (vs ideal+Iw)\n", vs_ideal_iw.pose_max_m);
  std::printf("  slip max / rms                  %.4g / %.4g m/s\n", sb.slip_max_mps,
              sb.slip_rms_mps);
  std::printf(
      "  outputs                         %s/{compare.json,compare.csv,ideal/,ideal_iw/,bullet/}\n",
      out.string().c_str());
  return 0;
}

}  // namespace

void RegisterCompare(CLI::App& app, Action* action) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run a world on the ideal model, the ideal model with wheel spin inertia Iw and Bullet, with "
      "the same law, and write DIR/{ideal,ideal_iw,bullet}/ (each run's trace.csv and "
      "summary.json), DIR/compare.json (convergence times in s and their ratios bullet/ideal and "
      "bullet/ideal_iw; RMS and max wheel-speed difference over the run relative to E0; max pose "
      "divergence in m; max and RMS slip in m/s) and DIR/compare.csv (t in s, robot, then wR, wL "
      "in rad/s and x, y in m of each engine side by side, and Bullet's slipR, slipL in m/s).");
  cmd->add_option("world", args->world, "World file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "Output folder (default runs/<world name>-compare/)");
  cmd->add_option("--law", args->law,
                  "Override controller.law: " + model::JoinNames(model::kLaws, " | "));
  cmd->add_option("--duration", args->duration, "Override duration (s)")->check(Positive());
  cmd->add_option("--dt", args->dt, "Override the control tick dt (s)")->check(Positive());
  AddSetOption(cmd, &args->set);
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, cmd, action] {
    *action = [args, cmd]() -> int {
      RunOverrides o;
      o.set = args->set;
      if (cmd->count("--law")) o.law = args->law;
      if (cmd->count("--duration")) o.duration_s = args->duration;
      if (cmd->count("--dt")) o.dt_s = args->dt;
      return RunCompare(*args, o);
    };
  });
}

}  // namespace tocsim::app

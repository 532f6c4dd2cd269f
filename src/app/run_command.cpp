// `tocsim run WORLD.yaml`: one run, its trace and summary.
#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "app/progress.h"
#include "app/run_pipeline.h"
#include "io/run_folder.h"
#include "io/trace_writer.h"
#include "io/world_schema.h"
#include "model/engine_kind.h"
#include "model/law.h"
#include "render/video_recorder.h"

namespace tocsim::app {
namespace {

struct RunArgs {
  std::string world;
  std::string law, engine, out, gain, alpha_max;
  double duration = 0, dt = 0;
  std::uint64_t seed = 0;
  int log_every = 0;
  int threads = 0;  // 0: all hardware threads
  bool quiet = false, wheel_inertia = false, profile = false;
  bool view = false;  // --view: DIR/view.html after the run
  std::vector<std::string> set;
  // --video: rendered while simulating
  std::string video, camera = "follow";
  int width = 1280, height = 720, msaa = render::RenderSettings{}.msaa_samples;
  double fps = 30.0, speed = 1.0;
};

void PrintSummary(const model::RunSummary& s, const std::filesystem::path& dir) {
  const auto opt = [](const std::optional<double>& v, const char* fmt) {
    char buf[64];
    if (!v) return std::string("not converged");
    std::snprintf(buf, sizeof(buf), fmt, *v);
    return std::string(buf);
  };
  std::printf("%s  law %s  engine %s  robots %d\n", s.world.c_str(), s.law.c_str(),
              s.engine.c_str(), s.n_robots);
  if (s.E0 == 0.0) {
    std::printf(
        "  convergence time t_c  0 s: E0 = 0, every robot starts at the reference, so the "
        "team is converged at t = 0\n");
  } else {
    std::printf("  convergence time t_c  %s\n", opt(s.convergence_time_s, "%.4f s").c_str());
  }
  if (s.formation) {
    // a formation's targets move: T* (a bound for a fixed target) does not apply
    const model::FormationReport& f = *s.formation;
    std::printf("  formation settled t_f %s (F <= %.3g m for good)\n",
                f.settle_time_s ? opt(f.settle_time_s, "%.3f s").c_str() : "never", f.tol_m);
    std::printf("  formation error F     final %.4g m, max %.4g m, rms last second %.4g m\n",
                f.final_error_m, f.max_error_m, f.rms_error_last_s_m);
    std::printf("  lower bound T*        - (none under a formation: its targets move)\n");
  } else {
    std::printf("  lower bound T*        %.4f s\n", s.lower_bound_s);
  }
  std::printf("  t_c / T*              %s\n",
              s.optimality_ratio ? opt(s.optimality_ratio, "%.3f").c_str() : "-");
  std::printf("  saturated fraction    %s\n",
              s.E0 == 0.0 ? "- (no tick before t_c)" : opt(s.saturated_fraction, "%.3f").c_str());
  std::printf("  max |tau|             %.4f N m (tau_max %.4f)\n", s.max_abs_torque_Nm,
              s.tau_max_Nm);
  std::printf("  final error E         %.3g rad/s (E0 %.4g)\n", s.final_error, s.E0);
  if (s.has_slip)
    std::printf("  slip max / rms        %.4g / %.4g m/s\n", s.slip_max_mps, s.slip_rms_mps);
  if (s.rigid) {
    const model::EnergyAudit& e = s.rigid->energy;
    std::printf(
        "  energy                motor work %.6g J, dissipated %.6g J, created max %.3g J "
        "per tick (%lld ticks re-run)\n",
        e.motor_work_J, e.dissipated_J, e.created_max_J, static_cast<long long>(e.refined_ticks));
    if (!s.rigid->support.empty()) {
      std::printf(
          "  support at rest       %.1f %% of the weight on the wheels, slip torque %.4g N m\n",
          100.0 * s.rigid->support[0].wheel_load_fraction, s.rigid->support[0].slip_torque_Nm);
    }
    if (s.rigid->contacts.count > 0) {
      std::printf("  robot contacts        %lld (max force %.4g N)\n",
                  static_cast<long long>(s.rigid->contacts.count), s.rigid->contacts.max_force_N);
    }
  }
  const std::string trace =
      io::HasTrace(dir) ? io::TraceIn(dir).filename().string() + "," : std::string();
  std::printf("  outputs               %s/{%ssummary.json}\n", dir.string().c_str(), trace.c_str());
  PrintWarnings(s.warnings);
}

// --profile: the loop's wall time by phase, as profile.json has it
void PrintProfile(const model::RunSummary& s) {
  std::fprintf(stderr, "profile: %.4g s of wall time over %lld ticks\n", s.wall_time_s,
               static_cast<long long>(s.ticks));
  std::fprintf(stderr, "  %-8s %12s %8s\n", "phase", "seconds", "share");
  for (const model::PhaseTime& p : model::ProfileRows(s.profile, s.wall_time_s)) {
    const double share = s.wall_time_s > 0.0 ? 100.0 * p.seconds / s.wall_time_s : 0.0;
    std::fprintf(stderr, "  %-8s %12.6f %7.1f%%\n", p.name, p.seconds, share);
  }
}

}  // namespace

void RegisterRun(CLI::App& app, Action* action) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a world and write DIR/trace.csv (one row per robot per logged tick: t,robot,x,y,yaw,v,"
      "omega,wR,wL,tauR,tauL,alpha,aR,aL,z,roll,pitch in SI units) and DIR/summary.json "
      "(convergence time, "
      "lower bound T*, optimality ratio, saturated fraction, ...).");
  cmd->add_option("world", args->world, "World file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--law", args->law,
                  "Override controller.law: " + model::JoinNames(model::kLaws, " | "));
  cmd->add_option("--gain", args->gain, "Override controller.gain k: a positive number or auto");
  cmd->add_option(
      "--alpha-max", args->alpha_max,
      "Override controller.alpha_max: auto (no-overshoot cap), inf (the raw law) or a number");
  cmd->add_option("--engine", args->engine,
                  "Override engine: " + model::JoinNames(model::kEngines, " | ") +
                      " (ideal: the paper's equations; bullet: rigid bodies)");
  cmd->add_option("--out", args->out, "Output folder (default runs/<world name>/)");
  cmd->add_option("--duration", args->duration, "Override duration (s)")->check(Positive());
  cmd->add_option("--dt", args->dt, "Override the control tick dt (s)")->check(Positive());
  cmd->add_option("--seed", args->seed, "Override noise.seed")->check(NonNegativeInteger());
  cmd->add_option("--log-every", args->log_every, "Write every K-th tick to trace.csv (default 1)")
      ->check(Positive());
  cmd->add_flag("--wheel-inertia", args->wheel_inertia,
                "Ideal model: add each wheel's spin inertia Iw to c1 (ALGORITHM.md section 1)");
  AddSetOption(cmd, &args->set);
  cmd->add_option("--threads", args->threads,
                  "Threads that step independent robots (default 0: all cores); the result does "
                  "not depend on it")
      ->check(NonNegativeInteger() & CLI::Range(0, 1024));
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->add_flag("--profile", args->profile,
                "Print the tick loop's wall time by phase (sense, control, clamp, measure, log, "
                "engine) to stderr and write DIR/profile.json");
  cmd->add_option("--video", args->video,
                  "Render while simulating to FILE.mp4 (H.264; .gif gives a GIF)");
  cmd->add_option("--width", args->width, "Video width in pixels (default 1280)");
  cmd->add_option("--height", args->height, "Video height in pixels (default 720)");
  cmd->add_option("--fps", args->fps, "Video frames per second (default 30)");
  cmd->add_option("--speed", args->speed, "Simulated seconds per video second (default 1)");
  cmd->add_option("--camera", args->camera, "follow (default) | top | chase");
  AddMsaaOption(cmd, &args->msaa);
  cmd->add_flag("--view", args->view,
                "Also write DIR/view.html, the run's page (as `tocsim view DIR`), after the run");
  cmd->footer(
      "World file keys (for --set KEY=VALUE; `tocsim schema --markdown` prints them as a "
      "table):\n" +
      io::WorldKeysText());
  cmd->callback([args, cmd, action] {
    *action = [args, cmd]() -> int {
      // one process, no children: a signal while nothing is being written exits at once
      g_exit_when_idle.store(true);
      RunOverrides o;
      if (cmd->count("--law")) o.law = args->law;
      if (cmd->count("--gain")) o.gain = args->gain;
      if (cmd->count("--alpha-max")) o.alpha_max = args->alpha_max;
      if (cmd->count("--engine")) o.engine = args->engine;
      if (cmd->count("--duration")) o.duration_s = args->duration;
      if (cmd->count("--dt")) o.dt_s = args->dt;
      if (cmd->count("--seed")) o.seed = args->seed;
      if (cmd->count("--log-every")) o.log_every = args->log_every;
      if (args->wheel_inertia) o.wheel_inertia = true;
      o.set = args->set;
      auto world = LoadWorldWithOverrides(args->world, o);
      if (!world) return Report(world.error());
      RunRequest req;
      if (cmd->count("--out") && args->out.empty()) {
        return Report(core::BadInput("", 0, "--out", "the output folder must not be empty"));
      }
      req.out_dir = args->out.empty() ? DefaultOutDir(*world) : std::filesystem::path(args->out);
      req.quiet = args->quiet;
      req.write_profile = args->profile;
      req.engine_options.threads = args->threads;
      std::unique_ptr<render::VideoRecorder> recorder;
      if (!args->video.empty()) {
        auto camera = render::ParseCameraMode(args->camera);
        if (!camera) return Report(camera.error());
        auto r = render::VideoRecorder::Open(
            *world, args->video,
            {.width = args->width, .height = args->height, .msaa_samples = args->msaa},
            {.fps = args->fps, .speed = args->speed, .camera = *camera});
        if (!r) return Report(r.error());
        recorder = std::move(*r);
        req.extra_observers.push_back(recorder.get());
      }
      auto summary = RunWorld(*world, req);
      if (!summary) return Report(summary.error());
      if (recorder) {
        if (auto s = recorder->Finish(); !s) return Report(s.error());
        std::printf("  video                 %s (%lld frames)\n", args->video.c_str(),
                    static_cast<long long>(recorder->frames_written()));
      }
      PrintSummary(*summary, req.out_dir);
      if (args->profile) PrintProfile(*summary);
      if (args->view) return WriteViewPage(req.out_dir, false);
      return 0;
    };
  });
}

}  // namespace tocsim::app

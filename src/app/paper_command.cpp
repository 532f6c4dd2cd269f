// `tocsim paper`: the paper's experiments (figures 6 to 11) under every law, the result table next
// to the paper's claims in renders/paper/results.md, and the plots it links.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>

#include "app/commands.h"
#include "app/run_pipeline.h"
#include "core/atomic_file.h"
#include "plot/plot.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

struct PaperArgs {
  std::string worlds = "worlds/paper";
  std::string out = "renders/paper";
  std::string runs = "runs/paper";
  double max_duration = 120.0;
  bool no_plots = false, quiet = false;
};

// the four laws of the study; "saturated-linear" is consensus with the no-overshoot gain
struct LawCase {
  const char* label;
  const char* law;
  bool gain_auto;
  const char* alpha_max;
};
constexpr LawCase kLaws[] = {{"consensus", "consensus", false, "auto"},
                             {"saturated-linear", "consensus", true, "auto"},
                             {"timeopt", "timeopt", false, "auto"},
                             {"timeopt-raw", "timeopt", false, "inf"},
                             {"timeopt-local", "timeopt-local", false, "auto"},
                             {"relay", "relay", false, "auto"}};

struct Row {
  std::string world, file, label;
  model::RunSummary s;
  int edges = 0;
};

std::string Fmt(const std::optional<double>& v, const char* fmt, const char* none = "n.c.") {
  if (!v) return none;
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, *v);
  return buf;
}

std::string Fmt(double v, const char* fmt) { return Fmt(std::optional<double>(v), fmt); }

// runs one world under one law; a run that has not converged is repeated 4x longer, up to the cap
core::Result<Row> RunCase(const fs::path& world_file, const LawCase& law, const PaperArgs& args) {
  RunOverrides o;
  o.law = law.law;
  o.gain = law.gain_auto ? "auto" : "1";
  o.alpha_max = law.alpha_max;
  for (int attempt = 0;; ++attempt) {
    auto world = LoadWorldWithOverrides(world_file.string(), o);
    if (!world) return world.error();
    // keep traces near 20,000 logged ticks however long the run
    const std::int64_t ticks = world->spec.tick_count();
    world->spec.log_every = static_cast<int>(std::max<std::int64_t>(1, (ticks + 19999) / 20000));
    RunRequest req;
    req.out_dir = fs::path(args.runs) / world->spec.name / law.label;
    req.quiet = args.quiet;
    auto s = RunWorld(*world, req);
    if (!s) return s.error();
    if (s->convergence_time_s || world->spec.duration_s >= args.max_duration) {
      return Row{world->spec.name, world_file.filename().string(), law.label, *s,
                 world->graph.edge_count()};
    }
    o.duration_s = std::min(args.max_duration, world->spec.duration_s * 4.0);
  }
}

const Row* Find(const std::vector<Row>& rows, const std::string& world, const std::string& label) {
  for (const Row& r : rows) {
    if (r.world == world && r.label == label) return &r;
  }
  return nullptr;
}

std::optional<double> Tc(const std::vector<Row>& rows, const std::string& world,
                         const std::string& label) {
  const Row* r = Find(rows, world, label);
  return r ? r->s.convergence_time_s : std::nullopt;
}

std::string Ratio(const std::optional<double>& a, const std::optional<double>& b) {
  if (!a || !b || *b <= 0) return "n/a";
  return Fmt(*a / *b, *a / *b < 10 ? "%.2fx" : "%.0fx");
}

std::string Table(const std::vector<Row>& rows) {
  std::ostringstream t;
  t << "| world | robots | edges | law | t_c (s) | T* (s) | t_c / T* | saturated | overshoot | "
       "swings |\n"
    << "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    t << "| " << r.world << " | " << r.s.n_robots << " | " << r.edges << " | " << r.label << " | "
      << Fmt(r.s.convergence_time_s, "%.3f", ("n.c. (" + Fmt(r.s.duration_s, "%.0f") + " s)").c_str())
      << " | " << Fmt(r.s.lower_bound_s, "%.4f") << " | " << Fmt(r.s.optimality_ratio, "%.2f", "-")
      << " | "
      << Fmt(r.s.saturated_fraction ? std::optional<double>(100.0 * *r.s.saturated_fraction)
                                    : std::nullopt,
             "%.0f%%", "-")
      << " | "
      << Fmt(100.0 * r.s.overshoot_rel, "%.1f%%") << " | " << r.s.max_crossings << " |\n";
  }
  return t.str();
}

std::string Claims(const std::vector<Row>& rows) {
  std::ostringstream c;
  const auto tc = [&](const char* w, const char* l) { return Tc(rows, w, l); };
  c << "## The paper's claims, and what we measure\n\n";

  // figures 6-8
  {
    const auto base = tc("fig6-8", "consensus"), fair = tc("fig6-8", "saturated-linear"),
               to = tc("fig6-8", "timeopt");
    c << "- **Figs. 6-8: the time-optimal law converges several times faster than the baseline "
         "(paper: 1.5 s vs 0.4 s, 3.75x).** We measure consensus (alpha = 1, k = 1) "
      << Fmt(base, "%.2f s") << " vs timeopt " << Fmt(to, "%.3f s") << ": " << Ratio(base, to)
      << " faster. The claim holds in kind and is larger here, because the k = 1 baseline never "
         "uses the motors' torque (it is slow for any robot: its time is ln(1/tol) / "
         "lambda_min(H), independent of tau_max). Against the fair saturated-linear baseline "
         "(k = 1 / (dt max H_ii), clamped) the gain is "
      << Ratio(fair, to) << " (" << Fmt(fair, "%.3f s") << " vs " << Fmt(to, "%.3f s")
      << "): most of the paper's speed-up comes from using the torque at all, not from "
         "the switching.\n";
    const Row* r = Find(rows, "fig6-8", "timeopt");
    if (r) {
      c << "- **Fig. 7: at least one motor sits at its extremal throughout the motion.** Under "
           "timeopt some motor is at tau_max on "
        << Fmt(100.0 * r->s.saturated_fraction.value_or(0.0), "%.0f%%")
        << " of the ticks before t_c: on every tick until alpha reaches its cap alpha_max (the "
           "sampled law's no-overshoot limit, ALGORITHM.md section 4), then the law is linear. "
           "Without the cap the law chatters at tau_max forever (see the tests).\n";
    }
    if (const Row* raw = Find(rows, "fig6-8", "timeopt-raw")) {
      c << "- **The cap's price.** The raw law (alpha_max = inf, `timeopt-raw`) sits at tau_max on "
        << Fmt(100.0 * raw->s.saturated_fraction.value_or(0.0), "%.0f%%")
        << " of the ticks before t_c, as the paper claims, and converges in "
        << Fmt(raw->s.convergence_time_s, "%.3f s") << " (t_c / T* = "
        << Fmt(raw->s.optimality_ratio, "%.2f")
        << "), against " << Fmt(tc("fig6-8", "timeopt"), "%.3f s")
        << " with the cap; but it never settles: its wheel speeds chatter by up to "
           "dt tau_max / (c1 - |c2|) and its torques flip between +-tau_max on every tick "
           "forever (final error "
        << Fmt(raw->s.final_error, "%.3g rad/s") << "). The cap trades that speed for a law "
           "that comes to rest.\n";
    }
  }
  // figure 9
  if (const Row* r = Find(rows, "fig9-noise", "timeopt")) {
    const auto& st = r->s.steady;
    const bool speed_ok = st.speed_error_max_rel < 0.02, accel_ok = st.accel_error_max_rel < 0.10;
    c << "- **Fig. 9: with noise, under 2 % error in wheel speed and under 10 % in wheel "
         "acceleration.** After t_c = "
      << Fmt(r->s.convergence_time_s, "%.3f s") << " we measure a steady-state speed error of "
      << Fmt(100 * st.speed_error_rms_rel, "%.2f%%") << " RMS / "
      << Fmt(100 * st.speed_error_max_rel, "%.2f%%") << " max of E0, and an acceleration error of "
      << Fmt(100 * st.accel_error_rms_rel, "%.1f%%") << " RMS / "
      << Fmt(100 * st.accel_error_max_rel, "%.1f%%")
      << " max of the initial acceleration; the motors sit at tau_max on "
      << Fmt(100 * st.torque_saturated_fraction, "%.0f%%") << " of those ticks. Speed claim "
      << (speed_ok ? "holds" : "does not hold") << ", acceleration claim "
      << (accel_ok ? "holds" : "does not hold")
      << (accel_ok ? "." : ": the capped law (alpha_max = 1 / (dt k max H)) passes "
                           "measurement noise through at a gain of about 1/dt, so the wheel "
                           "acceleration is as noisy as the speed measurement divided by dt.")
      << " (noise: speed_std 0.02 rad/s, torque_std 0.0005 N m; the paper gives no noise level.)\n";
  }
  // figure 10
  {
    c << "- **Fig. 10: convergence time vs number of robots (complete graph).** The paper says "
         "both that more robots converge faster and slower. We measure timeopt ";
    for (int n = 3; n <= 6; ++n) {
      c << (n > 3 ? ", " : "") << "n = " << n << ": "
        << Fmt(tc(("fig10-n" + std::to_string(n)).c_str(), "timeopt"), "%.3f s");
    }
    c << "; consensus ";
    for (int n = 3; n <= 6; ++n) {
      c << (n > 3 ? ", " : "") << "n = " << n << ": "
        << Fmt(tc(("fig10-n" + std::to_string(n)).c_str(), "consensus"), "%.2f s");
    }
    const Row* r3 = Find(rows, "fig10-n3", "timeopt");
    const Row* r6 = Find(rows, "fig10-n6", "timeopt");
    if (r3 && r6) {
      if (std::abs(r3->s.lower_bound_s - r6->s.lower_bound_s) < 1e-12) {
        c << ". T* is the same for every n (" << Fmt(r3->s.lower_bound_s, "%.4f s")
          << ": the robot furthest from the reference is among the first three)";
      } else {
        c << ". T* goes from " << Fmt(r3->s.lower_bound_s, "%.4f s") << " (n = 3) to "
          << Fmt(r6->s.lower_bound_s, "%.4f s") << " (n = 6)";
      }
      c << ", so the growth is the law's own: t_c / T* goes from "
        << Fmt(r3->s.optimality_ratio, "%.2f") << " to " << Fmt(r6->s.optimality_ratio, "%.2f")
        << ". With one global alpha, the busiest motor of the team sets the pace and every other "
           "robot moves slower than it could; in a complete graph each robot's torque also mixes "
           "in the errors of all the others, so the more robots, the further each one is from "
           "its own bang-bang path. Under the k = 1 baseline the time grows with n too, because "
           "lambda_min(H) of a complete graph pinned at one robot shrinks with n. Our answer to "
           "the paper's contradiction: more robots converge slower, under every law.\n";
    }
  }
  // figure 11
  {
    const auto a = tc("fig11a-complete", "timeopt"), b = tc("fig11b-minus-2", "timeopt"),
               cc = tc("fig11c-minus-4", "timeopt");
    const Row* ra = Find(rows, "fig11a-complete", "timeopt");
    const Row* rc = Find(rows, "fig11c-minus-4", "timeopt");
    c << "- **Fig. 11: removing edges slows convergence, and with four pairs removed the law "
         "oscillates.** timeopt: complete "
      << Fmt(a, "%.3f s") << ", without 6-4 and 6-5 " << Fmt(b, "%.3f s")
      << ", without four pairs " << Fmt(cc, "%.3f s") << "; consensus: "
      << Fmt(tc("fig11a-complete", "consensus"), "%.2f s") << ", "
      << Fmt(tc("fig11b-minus-2", "consensus"), "%.2f s") << ", "
      << Fmt(tc("fig11c-minus-4", "consensus"), "%.2f s") << ". Slower with fewer edges: "
      << ((a && b && cc && *a <= *b && *b <= *cc) ? "holds" : "does not hold in every case")
      << ". Oscillation (the most times one wheel's error swings across the 2 % band): "
      << (ra ? std::to_string(ra->s.max_crossings) : "n/a") << " complete vs "
      << (rc ? std::to_string(rc->s.max_crossings) : "n/a")
      << " without four pairs under timeopt. The k = 1 baseline's time does not change at all: "
         "its slowest mode is the followers moving together against the leader, which only the "
         "edges from robot 0 carry, and no removed pair touches robot 0. Under timeopt the "
         "missing edges cost a few ticks. With alpha capped at the no-overshoot gain the sampled "
         "law settles without ringing; the paper's oscillatory Fig. 11c looks like the uncapped "
         "law's chatter (run a world with `alpha_max: inf` to see it).\n";
  }
  return c.str();
}

// the rigid-body paragraph: does the paper's law hold up on Bullet?
// one run of `law` on `world_file` with the given overrides, into runs/paper/relay/<tag>
core::Result<model::RunSummary> RunExtra(const fs::path& world_file, RunOverrides o,
                                         const std::string& tag, const PaperArgs& args) {
  auto world = LoadWorldWithOverrides(world_file.string(), o);
  if (!world) return world.error();
  RunRequest req;
  req.out_dir = fs::path(args.runs) / "relay" / tag;
  req.quiet = args.quiet;
  if (!args.quiet) std::fprintf(stderr, "[paper] %s: %s\n", world_file.filename().c_str(), tag.c_str());
  return RunWorld(*world, req);
}

/// What `relay` adds (ALGORITHM.md section 8): the paper worlds against the paper's law, T* and
/// the relay bound; noise over seeds; Bullet, also where the wheels slip.
struct RelayStudy {
  struct Seeds {
    std::string law;
    int runs = 0, converged = 0;
    double worst_ratio = 0.0, mean_ratio = 0.0;
    std::int64_t reversals = 0;
  };
  std::vector<Seeds> noise;
  std::vector<std::pair<std::string, model::RunSummary>> bullet;  // "world / law", summary
};

core::Result<RelayStudy> RunRelayStudy(const std::vector<fs::path>& files, const PaperArgs& args) {
  RelayStudy study;
  // noise: the fig9 world over 20 seeds
  const auto fig9 = std::find_if(files.begin(), files.end(), [](const fs::path& p) {
    return p.filename().string().rfind("fig9", 0) == 0;
  });
  for (const char* law : {"timeopt", "relay"}) {
    if (fig9 == files.end()) break;
    RelayStudy::Seeds st;
    st.law = law;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      RunOverrides o;
      o.law = law;
      o.seed = seed;
      auto s = RunExtra(*fig9, o, std::string("fig9-seeds/") + law + "/" + std::to_string(seed), args);
      if (!s) return s.error();
      ++st.runs;
      st.reversals += s->reversals;
      if (!s->optimality_ratio) continue;
      ++st.converged;
      st.worst_ratio = std::max(st.worst_ratio, *s->optimality_ratio);
      st.mean_ratio += *s->optimality_ratio / 20.0;
    }
    study.noise.push_back(st);
  }
  // Bullet: figures 6-8, and the slipping pioneer next to worlds/paper
  std::vector<fs::path> rigid_worlds = {files.front()};
  const fs::path slip = fs::path(args.worlds).parent_path() / "pioneer_slip.yaml";
  if (fs::exists(slip)) rigid_worlds.push_back(slip);
  for (const fs::path& f : rigid_worlds) {
    for (const char* law : {"timeopt", "relay"}) {
      RunOverrides o;
      o.law = law;
      o.engine = "bullet";
      auto s = RunExtra(f, o, "bullet/" + f.stem().string() + "/" + law, args);
      if (!s) return s.error();
      study.bullet.emplace_back(s->world + " / " + law, *s);
    }
  }
  return study;
}

std::string RelaySection(const std::vector<Row>& rows, const RelayStudy& study) {
  std::ostringstream r;
  r << "## relay: a law at the physical limit\n\n"
    << "`relay` (ALGORITHM.md section 8) passes the reference on one hop per tick in messages and "
       "drives each robot straight to it in minimum time, the last tick deadbeat. No law whose "
       "information moves one hop per tick can land every robot before the relay bound T* + d_max "
       "dt (d_max: most hops from a pinned robot); relay lands within one tick of it.\n\n"
    << "| world | T* (s) | d_max | relay bound (s) | timeopt t_c / T* | relay t_c / T* | relay "
       "reversals | timeopt reversals |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& rl : rows) {
    if (rl.label != std::string("relay")) continue;
    const Row* to = Find(rows, rl.world, "timeopt");
    r << "| " << rl.world << " | " << Fmt(rl.s.lower_bound_s, "%.4f") << " | " << rl.s.max_hops
      << " | " << Fmt(rl.s.relay_bound_s, "%.4f") << " | "
      << (to ? Fmt(to->s.optimality_ratio, "%.3f") : "-") << " | "
      << Fmt(rl.s.optimality_ratio, "%.3f") << " | " << rl.s.reversals << " | "
      << (to ? std::to_string(to->s.reversals) : "-") << " |\n";
  }
  if (!study.noise.empty()) {
    r << "\nWith noise (the fig9 world, seeds 1-20):\n\n| law | converged | mean t_c / T* | worst "
         "t_c / T* | reversals after t_c (all seeds) |\n|---|---:|---:|---:|---:|\n";
    for (const auto& st : study.noise) {
      r << "| " << st.law << " | " << st.converged << " / " << st.runs << " | "
        << Fmt(st.mean_ratio * 20.0 / std::max(1, st.converged), "%.3f") << " | "
        << Fmt(st.worst_ratio, "%.3f") << " | " << st.reversals << " |\n";
    }
  }
  if (!study.bullet.empty()) {
    r << "\nOn Bullet (`pioneer-slip`: one pioneer at tau_max 9 N m, whose wheels slip from the "
         "first tick):\n\n| world / law | t_c (s) | T* (s) | reversals | final E / E0 | slip max "
         "(m/s) |\n|---|---:|---:|---:|---:|---:|\n";
    for (const auto& [name, s] : study.bullet) {
      r << "| " << name << " | " << Fmt(s.convergence_time_s, "%.3f") << " | "
        << Fmt(s.lower_bound_s, "%.4f") << " | " << s.reversals << " | "
        << Fmt(s.E0 > 0 ? s.final_error / s.E0 : 0.0, "%.2g") << " | "
        << Fmt(s.slip_max_mps, "%.2g") << " |\n";
    }
  }
  return r.str();
}

std::string RigidBodies(const std::vector<Row>& rigid) {
  const auto tc = [&](const char* tag) { return Tc(rigid, rigid.empty() ? "" : rigid[0].world, tag); };
  const Row* bullet = rigid.size() == 3 ? &rigid[2] : nullptr;
  std::ostringstream r;
  r << "## On rigid bodies\n\n"
    << "The world of figures 6-8 under timeopt on the paper's model, on the model with wheel spin "
       "inertia (c1 += Iw), and on Bullet (URDF robots on btMultiBody, contact and friction; the "
       "controller is the same and does not know Iw): t_c = "
    << Fmt(tc("ideal"), "%.3f s") << " / " << Fmt(tc("ideal_iw"), "%.3f s") << " / "
    << Fmt(tc("bullet"), "%.3f s");
  if (tc("bullet") && tc("ideal") && tc("ideal_iw")) {
    r << "; Bullet / ideal = " << Fmt(*tc("bullet") / *tc("ideal"), "%.3f")
      << ", Bullet / ideal+Iw = " << Fmt(*tc("bullet") / *tc("ideal_iw"), "%.3f");
  }
  if (bullet && bullet->s.has_slip) {
    r << "; largest wheel slip " << Fmt(bullet->s.slip_max_mps, "%.2g m/s");
  }
  r << ". The wheel inertia the paper leaves out explains part of the gap; the rest is the rigid "
       "body's own coupling (the centre of mass sits off the axle). At tau_max = 0.05 N m instead "
       "of 0.02 the burger's wheels slip on Bullet (the load shifts onto the caster) and the "
       "rigid-body team converges several times slower than the model predicts: run `tocsim "
       "compare` with a larger tau_max to see it.\n";
  return r.str();
}

int RunPaper(const PaperArgs& args) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(args.worlds, ec)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  if (ec || files.empty()) {
    return Report(core::BadInput(args.worlds, 0, "--worlds", "no world files (*.yaml) in this folder"));
  }
  std::sort(files.begin(), files.end());
  // figures 6-8 first, in the paper's order
  std::stable_partition(files.begin(), files.end(),
                        [](const fs::path& p) { return p.filename().string().rfind("fig6", 0) == 0; });
  std::stable_partition(files.begin() + 1, files.end(),
                        [](const fs::path& p) { return p.filename().string().rfind("fig9", 0) == 0; });

  std::vector<Row> rows;
  for (const fs::path& f : files) {
    for (const LawCase& law : kLaws) {
      if (!args.quiet) std::fprintf(stderr, "[paper] %s under %s\n", f.filename().c_str(), law.label);
      auto row = RunCase(f, law, args);
      if (!row) return Report(row.error());
      rows.push_back(std::move(row.value()));
    }
  }

  // figures 6-8 once more on rigid bodies: the same law on the ideal model, the ideal model with
  // wheel spin inertia, and Bullet (a compare folder that `tocsim plot` overlays)
  std::vector<Row> rigid;
  const fs::path rigid_dir = fs::path(args.runs) / "fig6-8-rigid";
  for (const auto& [tag, engine, iw] : {std::tuple{"ideal", "ideal", false},
                                        std::tuple{"ideal_iw", "ideal", true},
                                        std::tuple{"bullet", "bullet", false}}) {
    RunOverrides o;
    o.law = "timeopt";
    o.engine = engine;
    o.wheel_inertia = iw;
    auto world = LoadWorldWithOverrides(files.front().string(), o);
    if (!world) return Report(world.error());
    RunRequest req;
    req.out_dir = rigid_dir / tag;
    req.quiet = args.quiet;
    if (!args.quiet) std::fprintf(stderr, "[paper] %s on %s\n", files.front().filename().c_str(), tag);
    auto s = RunWorld(*world, req);
    if (!s) return Report(s.error());
    rigid.push_back(Row{world->spec.name, files.front().filename().string(), tag, *s,
                        world->graph.edge_count()});
  }

  auto study = RunRelayStudy(files, args);
  if (!study) return Report(study.error());

  fs::create_directories(args.out, ec);
  if (ec) return Report(core::Internal("cannot create " + args.out + ": " + ec.message()));
  std::vector<std::string> pictures;
  if (!args.no_plots) {
    plot::PlotOptions po;
    const auto rel = [&](const fs::path& p) { return fs::relative(p, args.out).string(); };
    // the manoeuvre of every law but the k = 1 baseline is over well within a second
    plot::PlotOptions po_series = po;
    po_series.t_max_s = 0.6;
    // figures 6-9: wheel speeds and accelerations of each law, baseline vs timeopt overlaid
    for (const char* w : {"fig6-8", "fig9-noise"}) {
      const fs::path dir = fs::path(args.runs) / w;
      if (!fs::exists(dir)) continue;
      const fs::path plot_dir = fs::path(args.out) / "plots" / w;
      auto pngs = plot::PlotFolder(dir, plot_dir, po_series);
      if (!pngs) return Report(pngs.error());
      // the overlays are linked (and committed); each law's own plots stay in its subfolder
      for (const auto& p : *pngs) {
        if (p.parent_path() == plot_dir) pictures.push_back(rel(p));
      }
    }
    {
      const fs::path plot_dir = fs::path(args.out) / "plots" / "fig6-8-rigid";
      auto pngs = plot::PlotFolder(rigid_dir, plot_dir, po_series);
      if (!pngs) return Report(pngs.error());
      for (const auto& p : *pngs) {
        if (p.parent_path() == plot_dir) pictures.push_back(rel(p));
      }
    }
    // figures 10 and 11: bar charts with T* marked
    const auto bars = [&](const std::string& prefix, const std::string& file,
                          const plot::BarChartLabels& labels,
                          const std::map<std::string, std::string>& group_names) -> int {
      std::vector<plot::BarRow> br;
      for (const Row& r : rows) {
        if (r.world.rfind(prefix, 0) != 0) continue;
        const auto g = group_names.find(r.world);
        br.push_back({g != group_names.end() ? g->second : r.world, r.label,
                      r.s.convergence_time_s, r.s.lower_bound_s});
      }
      if (br.empty()) return 0;
      auto png = plot::WriteBarChart(br, labels, fs::path(args.out) / file, po);
      if (!png) return Report(png.error());
      pictures.push_back(rel(*png));
      return 0;
    };
    if (int rc = bars("fig10", "fig10_robots.png",
                      {"Fig. 10: convergence time vs number of robots (complete graph)", "team"},
                      {{"fig10-n3", "3 robots"}, {"fig10-n4", "4 robots"}, {"fig10-n5", "5 robots"},
                       {"fig10-n6", "6 robots"}});
        rc) {
      return rc;
    }
    if (int rc = bars("fig11", "fig11_topology.png",
                      {"Fig. 11: convergence time vs topology (6 robots)", "graph"},
                      {{"fig11a-complete", "complete"}, {"fig11b-minus-2", "without 6-4, 6-5"},
                       {"fig11c-minus-4", "without four pairs"}});
        rc) {
      return rc;
    }
  }

  // the report
  const std::string table = Table(rows);
  std::ostringstream md;
  md << "# The paper's experiments, reproduced\n\n"
     << "Made by `tocsim paper` (`scripts/paper.sh`) on the ideal model: TurtleBot3-Burger-class "
        "robots (models/burger), tau_max = 0.05 N m, dt = 1 ms, tol = 2 % of E0. Worlds: "
        "`worlds/paper/`. Runs (trace.csv, summary.json): `runs/paper/<world>/<law>/`. "
        "`n.c.` = not converged within the time given; a run that has not converged is repeated "
        "4x longer, up to "
     << Fmt(args.max_duration, "%.0f") << " s.\n\n"
     << "Laws: `consensus` is the paper's baseline (alpha = 1, k = 1); `saturated-linear` is "
        "`consensus` with the largest no-overshoot gain k = 1 / (dt max H_ii), clamped per motor "
        "(the fair baseline of ALGORITHM.md section 7); `timeopt` is the paper's law with "
        "alpha_max = auto; `timeopt-raw` the same law uncapped (alpha_max = inf, it chatters); "
        "`timeopt-local` is our distributed variant; `relay` the law at the limit (below).\n\n"
     << "T* is the lower bound no controller can beat under the torque limit; t_c / T* is how far "
        "a law is from it. `saturated` is the share of ticks before t_c with some motor at "
        "tau_max; `overshoot` is the largest excursion of a wheel-speed error past zero, in % of "
        "E0.\n\n"
     << table << "\n"
     << Claims(rows) << "\n" << RigidBodies(rigid) << "\n" << RelaySection(rows, *study);
  if (!pictures.empty()) {
    md << "\n## Pictures\n\n";
    for (const auto& p : pictures) md << "- [" << p << "](" << p << ")\n";
    md << "\n![Figure 10](fig10_robots.png)\n\n![Figure 11](fig11_topology.png)\n";
  }
  const fs::path report = fs::path(args.out) / "results.md";
  if (auto s = core::WriteFileAtomically(report, md.str()); !s) return Report(s.error());
  std::printf("%s\n%s\n%s\n%s", table.c_str(), Claims(rows).c_str(), RigidBodies(rigid).c_str(),
              RelaySection(rows, *study).c_str());
  std::printf("\nwrote %s\n", report.string().c_str());
  return 0;
}

}  // namespace

void RegisterPaper(CLI::App& app, Action* action) {
  auto args = std::make_shared<PaperArgs>();
  CLI::App* cmd = app.add_subcommand(
      "paper",
      "Run the paper's experiments (worlds/paper: figures 6-11) under consensus, the "
      "saturated-linear baseline, timeopt (capped and raw), timeopt-local and relay; print the table and write "
      "renders/paper/results.md with the paper's claims next to our numbers, plus plots.");
  cmd->add_option("--worlds", args->worlds, "Folder of world files (default worlds/paper)");
  cmd->add_option("--out", args->out, "Folder for results.md and plots (default renders/paper)");
  cmd->add_option("--runs", args->runs, "Folder for the run outputs (default runs/paper)");
  cmd->add_option("--max-duration", args->max_duration,
                  "Longest simulated time (s) for a law that has not converged (default 120)")
      ->check(Positive());
  cmd->add_flag("--no-plots", args->no_plots, "Skip the gnuplot pictures");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, action] { *action = [args] { return RunPaper(*args); }; });
}

}  // namespace tocsim::app

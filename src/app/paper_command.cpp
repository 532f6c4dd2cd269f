// `tocsim paper`: the sweeps of a paper manifest (worlds/paper/paper.yaml) through the sweep
// machinery, then renders/paper/results.md and its plots from the manifest and the run folders.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "app/commands.h"
#include "app/paper_report.h"
#include "app/run_pipeline.h"
#include "app/sweep.h"
#include "core/atomic_file.h"
#include "io/paper_manifest.h"
#include "plot/plot.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

struct PaperArgs {
  std::string manifest = "worlds/paper/paper.yaml";
  std::string out = "renders/paper";
  std::string runs = "runs/paper";
  int jobs = 0;
  bool no_plots = false, quiet = false, force = false;
};

// every sweep of the manifest, each point checked before anything runs; then each on the local
// backend and gathered; returns the number of failed runs
core::Result<std::uint64_t> RunSweeps(const io::PaperManifest& m, const PaperArgs& args) {
  for (const io::PaperSweep& s : m.sweeps) {
    if (auto v = ValidateSweep(s.spec); !v) return v.error();
  }
  std::uint64_t failed = 0;
  for (const io::PaperSweep& s : m.sweeps) {
    auto launch = PrepareSweep(s.spec, fs::path(args.runs) / s.spec.name, args.force);
    if (!launch) return launch.error();
    launch->jobs = args.jobs > 0
                       ? args.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    launch->quiet = args.quiet;
    if (!args.quiet) {
      std::fprintf(stderr, "[%s] %llu runs, %zu to run\n", s.spec.name.c_str(),
                   static_cast<unsigned long long>(s.spec.run_count()), launch->runs.size());
    }
    if (auto r = RunLocal(*launch); !r) return r.error();
    auto g = GatherSweep(launch->dir, !args.no_plots, true);
    if (!g) return g.error();
    failed += g->failed + g->missing;
  }
  return failed;
}

// a laws / compare folder for `tocsim plot`: one link per value of the overlay's axis
core::Result<fs::path> OverlayFolder(const io::PaperManifest& m, const PaperData& data,
                                     const io::PaperOverlay& o, const PaperArgs& args) {
  const fs::path dir = fs::path(args.runs) / "overlays" / o.name;
  std::error_code ec;
  fs::remove_all(dir, ec);  // links only: their targets stay
  fs::create_directories(dir, ec);
  if (ec) return core::Internal("cannot create " + dir.string() + ": " + ec.message());
  const io::PaperSweep& s = *m.sweep(o.sweep);
  std::size_t axis = 0;
  while (s.spec.axes[axis].key != o.by) ++axis;
  for (const PaperRun* r : SelectRuns(m, data, o.sweep, o.where)) {
    if (!r->ok || fs::exists(dir / r->values[axis])) continue;
    fs::create_directory_symlink(fs::absolute(r->folder), dir / r->values[axis], ec);
    if (ec) return core::Internal("cannot link " + r->folder.string() + ": " + ec.message());
  }
  return dir;
}

core::Status BarChart(const io::PaperManifest& m, const PaperData& data, const io::PaperBars& b,
                      const PaperArgs& args, PaperPictures* pictures) {
  const io::PaperSweep& s = *m.sweep(b.sweep);
  std::size_t series = 0;
  while (s.spec.axes[series].key != b.series) ++series;
  std::vector<plot::BarRow> rows;
  for (const auto& [value, label] : b.groups) {
    io::PaperWhere where = b.where;
    where.emplace_back(b.group_by, value);
    for (const PaperRun* r : SelectRuns(m, data, b.sweep, where)) {
      const auto t = r->metrics.find("convergence_time"), lb = r->metrics.find("lower_bound");
      rows.push_back({label, r->values[series],
                      t == r->metrics.end() ? std::nullopt : std::optional<double>(t->second),
                      lb == r->metrics.end() ? 0.0 : lb->second});
    }
  }
  if (rows.empty()) return core::Ok{};
  auto png = plot::WriteBarChart(rows, {b.title, b.x_label}, fs::path(args.out) / b.file,
                                 plot::PlotOptions{});
  if (!png) return png.error();
  pictures->links.push_back(b.file);
  pictures->embeds.push_back(b.file);
  return core::Ok{};
}

core::Result<PaperPictures> MakePlots(const io::PaperManifest& m, const PaperData& data,
                                      const PaperArgs& args) {
  PaperPictures pictures;
  pictures.skipped = args.no_plots;
  for (const io::PaperSection& sec : m.sections) {
    for (const io::PaperOverlay& o :
         args.no_plots ? std::vector<io::PaperOverlay>{} : sec.overlays) {
      auto dir = OverlayFolder(m, data, o, args);
      if (!dir) return dir.error();
      plot::PlotOptions po;
      po.t_max_s = o.t_max_s;
      const fs::path plot_dir = fs::path(args.out) / "plots" / o.name;
      auto pngs = plot::PlotFolder(*dir, plot_dir, po);
      if (!pngs) return pngs.error();
      // the overlays are linked (and committed); each run's own plots stay in its subfolder
      for (const fs::path& p : *pngs) {
        if (p.parent_path() == plot_dir)
          pictures.links.push_back(fs::relative(p, args.out).string());
      }
    }
    for (const io::PaperBars& b : args.no_plots ? std::vector<io::PaperBars>{} : sec.bars) {
      if (auto s = BarChart(m, data, b, args, &pictures); !s) return s.error();
    }
  }
  return pictures;
}

int RunPaper(const PaperArgs& args) {
  auto manifest = io::ReadPaperManifest(args.manifest);
  if (!manifest) {
    core::Diagnostic d = manifest.error();
    std::error_code absent;
    if (!fs::exists(args.manifest, absent)) {
      d.message += " (run it from the repository's top folder, or give --manifest PATH)";
    }
    return Report(d);
  }
  auto failed = RunSweeps(*manifest, args);
  if (!failed) return Report(failed.error());
  const PaperData data = LoadPaperData(*manifest, args.runs);
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) return Report(core::Internal("cannot create " + args.out + ": " + ec.message()));
  auto pictures = MakePlots(*manifest, data, args);
  if (!pictures) return Report(pictures.error());
  const std::string md = RenderResults(*manifest, data, *pictures);
  const fs::path report = fs::path(args.out) / "results.md";
  if (auto s = core::WriteFileAtomically(report, md); !s) return Report(s.error());
  if (!args.quiet) std::printf("%s\n", md.c_str());
  std::printf("wrote %s\n", report.string().c_str());
  if (*failed) {
    std::fprintf(stderr,
                 "error: %llu runs failed or are missing; see the sweep.csv files under %s\n",
                 static_cast<unsigned long long>(*failed), args.runs.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

void RegisterPaper(CLI::App& app, Action* action) {
  auto args = std::make_shared<PaperArgs>();
  CLI::App* cmd = app.add_subcommand(
      "paper",
      "Run the paper's study: the sweeps listed in a manifest (default worlds/paper/paper.yaml: "
      "figures 6-11 under consensus, saturated-linear, timeopt, timeopt-raw, timeopt-local and "
      "relay; "
      "figure 9 over 20 seeds; rigid bodies) through the sweep machinery into RUNS/<sweep>/, then "
      "write OUT/results.md (the paper's claims next to our numbers, as the manifest says) and "
      "plots. "
      "Runs already done are skipped, as in `tocsim sweep`.");
  cmd->add_option("--manifest", args->manifest,
                  "The paper manifest (default worlds/paper/paper.yaml)");
  cmd->add_option("--out", args->out, "Folder for results.md and plots (default renders/paper)");
  cmd->add_option("--runs", args->runs, "Folder for the sweep folders (default runs/paper)");
  cmd->add_option("-j,--jobs", args->jobs, "Runs at once (default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--force", args->force, "Run every run again, done or not");
  cmd->add_flag("--no-plots", args->no_plots, "Skip the gnuplot pictures");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr, no report on stdout");
  cmd->callback([args, action] { *action = [args] { return RunPaper(*args); }; });
}

}  // namespace tocsim::app

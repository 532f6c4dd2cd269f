// `tocsim view DIR`: one self-contained HTML page for a run, compare or sweep folder.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "app/commands.h"
#include "app/run_pipeline.h"
#include "io/run_folder.h"
#include "view/view.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kViewFile = "view.html";  // the page beside the data

struct ViewArgs {
  std::string dir, out;
  double fps = 0;  // 0: the default sampling
  double max_mb = view::PageOptions{}.max_mb;
  bool all = false, quiet = false;
};

void Say(const view::PageReport& r, bool quiet) {
  if (quiet) return;
  if (r.samples > 0) {
    std::printf("wrote %s (%.2f MB, %zu samples, one every %.4g s)\n", r.path.string().c_str(),
                static_cast<double>(r.bytes) / 1e6, r.samples, r.sample_dt_s);
  } else {
    std::printf("wrote %s (%.2f MB)\n", r.path.string().c_str(),
                static_cast<double>(r.bytes) / 1e6);
  }
}

// --all on a sweep: each run's page beside it, before the sweep's page that links to them
int WriteRunPages(const fs::path& dir, const view::PageOptions& options, bool quiet) {
  std::error_code ec;
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(io::In(dir, io::kSweepRunsDir), ec)) {
    if (e.is_directory(ec) && fs::exists(io::In(e.path(), io::kSummaryFile), ec))
      runs.push_back(e.path());
  }
  std::sort(runs.begin(), runs.end());
  for (const fs::path& run : runs) {
    auto r = view::WritePage(run, run / kViewFile, options);
    if (!r) return Report(r.error());
    Say(*r, quiet);
  }
  return 0;
}

int ViewFolder(const ViewArgs& a) {
  const fs::path dir = a.dir;
  view::PageOptions options;
  if (a.fps > 0) options.fps = a.fps;
  options.max_mb = a.max_mb;
  auto kind = view::DetectFolder(dir);
  if (!kind) return Report(kind.error());
  if (a.all && *kind != view::FolderKind::kSweep) {
    return Report(core::BadInput(dir.string(), 0, "--all", "only a sweep folder has run pages"));
  }
  if (a.all) {
    if (int code = WriteRunPages(dir, options, a.quiet); code != 0) return code;
  }
  const fs::path out = a.out.empty() ? dir / kViewFile : fs::path(a.out);
  auto r = view::WritePage(dir, out, options);
  if (!r) return Report(r.error());
  Say(*r, a.quiet);
  return 0;
}

}  // namespace

int WriteViewPage(const fs::path& run_dir, bool quiet) {
  auto r = view::WritePage(run_dir, run_dir / kViewFile, view::PageOptions{});
  if (!r) return Report(r.error());
  Say(*r, quiet);
  return 0;
}

void RegisterView(CLI::App& app, Action* action) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write one self-contained HTML page (default DIR/view.html) for a run, compare or sweep "
      "folder: it opens from file:// in a current browser with no server and no network. A run "
      "page shows the robots in 3-D (three.js) with a timeline, the renderer's cameras, a HUD, the "
      "summary and any anomaly; clicking a robot plots its wheel speeds, torques, slip and pitch. "
      "A compare page overlays the ideal model as ghosts over Bullet; a sweep page has the "
      "sweep's tables (sortable), its t_c plots and links to each run's page.");
  cmd->add_option("dir", args->dir, "Run, compare or sweep folder")->required();
  cmd->add_option("--out", args->out, "The page (default DIR/view.html)");
  cmd->add_option("--fps", args->fps,
                  "Samples per simulated second kept in the page (default 60, more for a short "
                  "run: at least 1000 samples when the trace has them)")
      ->check(Positive());
  cmd->add_option("--max-mb", args->max_mb,
                  "Size budget of the page in MB (default 64): a larger page is refused with the "
                  "--fps that fits")
      ->check(Positive());
  cmd->add_flag("--all", args->all,
                "Sweep folder: also write each run's page, runs/NNNN/view.html");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  cmd->callback([args, action] { *action = [args]() -> int { return ViewFolder(*args); }; });
}

}  // namespace tocsim::app

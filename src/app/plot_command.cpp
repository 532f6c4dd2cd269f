// `tocsim plot RUN_DIR_OR_COMPARE_DIR`: PNG plots of finished runs with gnuplot.
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/run_pipeline.h"
#include "plot/plot.h"

namespace tocsim::app {
namespace {

struct PlotArgs {
  std::string dir, out, size = "1000x600";
  double t_max = 0;
  bool quiet = false;
};

// "WxH" in pixels, each side 100..10000
core::Result<std::pair<int, int>> ParseSize(const std::string& text) {
  const auto bad = [&text] {
    return core::BadInput("", 0, "--size",
                          "\"" + text +
                              "\" is not WIDTHxHEIGHT in pixels (each 100..10000), "
                              "e.g. 1000x600");
  };
  const std::size_t x = text.find('x');
  if (x == std::string::npos) return bad();
  const auto side = [](const std::string& s, int* out) {
    if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    *out = std::stoi(s);
    return *out >= 100 && *out <= 10000;
  };
  int w = 0, h = 0;
  if (!side(text.substr(0, x), &w) || !side(text.substr(x + 1), &h)) return bad();
  return std::pair<int, int>{w, h};
}

}  // namespace

void RegisterPlot(CLI::App& app, Action* action) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Plot finished runs with gnuplot as PNGs. A run folder (trace.csv + summary.json) gets "
      "wheel speeds, wheel accelerations, torques with +-tau_max and the error E(t)/E0 with the "
      "tol band, t_c and T*; a folder of runs of one world under different laws also gets them "
      "overlaid (dashed consensus, solid timeopt); a compare folder (ideal/, ideal_iw/, bullet/) "
      "gets the ideal and rigid-body curves overlaid. A formation run also gets "
      "formation_error.png "
      "(F(t) = max_i |p_i - s_i| with the tol band and the settle time t_f) and "
      "formation_paths.png (each robot's x-y path solid over its slot's dashed, equal axes). Needs "
      "the Debian package gnuplot-nox.");
  cmd->add_option("dir", args->dir, "Run folder, folder of runs, or compare folder")->required();
  cmd->add_option("--out", args->out, "Output folder (default DIR/plots/)");
  cmd->add_option("--size", args->size, "PNG size in pixels, WIDTHxHEIGHT (default 1000x600)");
  cmd->add_option("--tmax", args->t_max, "Plot time series up to this simulated time (s)")
      ->check(Positive());
  cmd->add_flag("-q,--quiet", args->quiet, "Do not print the PNG paths");
  cmd->callback([args, action, cmd] {
    *action = [args, cmd]() -> int {
      auto size = ParseSize(args->size);
      if (!size) return Report(size.error());
      plot::PlotOptions options;
      options.width_px = size->first;
      options.height_px = size->second;
      if (cmd->count("--tmax")) options.t_max_s = args->t_max;
      const std::filesystem::path dir(args->dir);
      const std::filesystem::path out =
          args->out.empty() ? dir / "plots" : std::filesystem::path(args->out);
      auto pngs = plot::PlotFolder(dir, out, options);
      if (!pngs) return Report(pngs.error());
      if (!args->quiet) {
        for (const auto& png : *pngs) std::printf("%s\n", png.string().c_str());
      }
      return 0;
    };
  });
}

}  // namespace tocsim::app

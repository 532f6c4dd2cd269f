#include "plot/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/check.h"
#include "io/run_folder.h"
#include "model/engine_kind.h"
#include "model/law.h"
#include "plot/gnuplot.h"
#include "plot/run_data.h"

namespace tocsim::plot {
namespace {

// at most this many points per curve: a 1000-pixel-wide plot cannot show more, and 100 robots
// over 20 s at dt = 1 ms would otherwise hand gnuplot millions of rows
constexpr std::size_t kMaxPointsPerCurve = 4000;
// above this many robots the key names no robots, only the line styles
constexpr int kMaxRobotsInKey = 12;
// E(t)/E0 is drawn on a log axis; exact zeros are lifted to the resolution of a double
constexpr double kLogFloor = 1e-16;

using Member = std::vector<double> RobotSeries::*;

std::size_t Stride(std::size_t n) {
  return std::max<std::size_t>(1, (n + kMaxPointsPerCurve - 1) / kMaxPointsPerCurve);
}

std::string Fmt(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, value);
  return buf;
}

// ten distinguishable colours (Tableau 10), one per robot, cycling for larger teams
std::string LineStyles() {
  static const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  std::string s;
  for (int i = 0; i < 10; ++i) {
    s += "set linetype " + std::to_string(i + 1) + " lc rgb \"" + kColours[i] + "\" lw 1\n";
  }
  s += "set linetype cycle 10\n";
  s += "set grid lc rgb \"#dddddd\" lt 1\n";
  return s;
}

// one data block per robot (blocks separated by two blank lines, gnuplot's `index`): t then the
// given columns, thinned to kMaxPointsPerCurve rows (the last sample always kept)
std::string RobotBlocks(const RunData& run, const std::vector<Member>& columns) {
  std::string out;
  for (std::size_t i = 0; i < run.robots.size(); ++i) {
    const RobotSeries& s = run.robots[i];
    out += "# robot " + std::to_string(i) + ": t";
    for (std::size_t c = 0; c < columns.size(); ++c) out += " col" + std::to_string(c + 2);
    out += "\n";
    const std::size_t n = s.t_s.size();
    const std::size_t stride = Stride(n);
    for (std::size_t k = 0; k < n; k += stride) {
      const std::size_t row = (k + stride >= n) ? n - 1 : k;
      out += Num(s.t_s[row]);
      for (Member m : columns) {
        out += ' ';
        out += Num((s.*m)[row]);
      }
      out += "\n";
      if (row == n - 1) break;
    }
    out += "\n\n";
  }
  return out;
}

std::string RunTitle(const RunData& run, const std::string& what) {
  return run.world + ": " + what + " (law " + run.law + ", " + run.engine + " engine, " +
         std::to_string(run.n_robots) + " robots)";
}

std::string TimeAxis(const RunData& run) {
  const double t0 = run.error_t_s.front();
  const double t1 = std::max(run.error_t_s.back(), t0 + 1e-9);
  return "set xlabel \"time t (s)\"\nset xrange [" + Num(t0) + ":" + Num(t1) + "]\n";
}

// a vertical line at time t with a key entry (drawn as an arrow, listed through a NaN curve)
std::string VerticalLine(double t, const std::string& style) {
  return "set arrow from first " + Num(t) + ", graph 0 to first " + Num(t) + ", graph 1 nohead " +
         style + " front\n";
}

// right (solid) and left (dashed) wheel of every robot, one colour per robot, for one quantity
Figure WheelPairFigure(const RunData& run, const std::string& name, const std::string& what,
                       const std::string& ylabel, Member right, Member left,
                       const std::string& extra_setup,
                       const std::vector<std::string>& extra_curves) {
  Figure f;
  f.name = name;
  const std::string data = name + ".dat";
  f.data_files.push_back({data, RobotBlocks(run, {right, left})});
  std::string& b = f.body;
  b += LineStyles();
  b += "set title " + Quote(RunTitle(run, what)) + " noenhanced\n";
  b += TimeAxis(run);
  b += "set ylabel " + Quote(ylabel) + "\n";
  b += "set key outside right top spacing 1.1\n";
  b += extra_setup;
  const bool name_robots = run.n_robots <= kMaxRobotsInKey;
  std::vector<std::string> curves;
  for (int i = 0; i < run.n_robots; ++i) {
    const std::string lc = " lc " + std::to_string(i % 10 + 1);
    const std::string source =
        (i == 0 ? Quote(data) : std::string("''")) + " index " + std::to_string(i);
    curves.push_back(source + " using 1:2 with lines" + lc + " dt 1 " +
                     (name_robots ? "title " + Quote("robot " + std::to_string(i)) : "notitle"));
    curves.push_back("'' index " + std::to_string(i) + " using 1:3 with lines" + lc +
                     " dt 2 notitle");
  }
  curves.push_back("NaN with lines lc \"black\" dt 1 title \"right wheel (solid)\"");
  curves.push_back("NaN with lines lc \"black\" dt 2 title \"left wheel (dashed)\"");
  curves.insert(curves.end(), extra_curves.begin(), extra_curves.end());
  b += "plot ";
  for (std::size_t c = 0; c < curves.size(); ++c) b += (c ? ", \\\n     " : "") + curves[c];
  b += "\n";
  return f;
}

Figure WheelSpeedsFigure(const RunData& run) {
  std::string setup;
  std::vector<std::string> extra = {
      Num(run.q_r[0]) + " with lines lc \"black\" dt 3 lw 1.5 title \"reference q_r (R, L)\"",
      Num(run.q_r[1]) + " with lines lc \"black\" dt 3 lw 1.5 notitle"};
  if (run.convergence_time_s) {
    setup += VerticalLine(*run.convergence_time_s, "lc \"black\" dt 4 lw 1.5");
    extra.push_back("NaN with lines lc \"black\" dt 4 lw 1.5 title " +
                    Quote("t_c = " + Fmt("%.4g", *run.convergence_time_s) + " s"));
  }
  return WheelPairFigure(run, "wheel_speeds", "wheel speeds", "wheel speed ω (rad/s)",
                         &RobotSeries::wR, &RobotSeries::wL, setup, extra);
}

Figure WheelAccelFigure(const RunData& run) {
  return WheelPairFigure(run, "wheel_accelerations", "wheel accelerations",
                         "wheel acceleration dω/dt (rad/s^2)", &RobotSeries::aR, &RobotSeries::aL,
                         "", {});
}

Figure TorqueFigure(const RunData& run) {
  const std::string tmax = Num(run.tau_max_Nm);
  const double margin = 0.15 * run.tau_max_Nm;
  std::string setup =
      "set yrange [" + Num(-run.tau_max_Nm - margin) + ":" + Num(run.tau_max_Nm + margin) + "]\n";
  std::vector<std::string> extra = {
      tmax + " with lines lc \"black\" dt (10,6) lw 2 title " +
          Quote("±τ_{max} = ±" + Fmt("%.4g", run.tau_max_Nm) + " N m"),
      "-" + tmax + " with lines lc \"black\" dt (10,6) lw 2 notitle"};
  return WheelPairFigure(run, "torques", "wheel torques", "wheel torque τ (N m)",
                         &RobotSeries::tauR, &RobotSeries::tauL, setup, extra);
}

Figure SlipFigure(const RunData& run) {
  return WheelPairFigure(run, "slip", "wheel slip (contact speed)", "slip speed (m/s)",
                         &RobotSeries::slipR, &RobotSeries::slipL, "", {});
}

std::string ErrorData(const RunData& run) {
  std::string out = "# t E(t)/E0\n";
  const std::size_t n = run.error.size();
  const std::size_t stride = Stride(n);
  for (std::size_t k = 0; k < n; k += stride) {
    const std::size_t row = (k + stride >= n) ? n - 1 : k;
    out += Num(run.error_t_s[row]) + " " + Num(std::max(run.error[row] / run.E0, kLogFloor)) + "\n";
    if (row == n - 1) break;
  }
  return out;
}

// the tol band, and T* (unless `with_lower_bound` is false: runs whose T* differ) and t_c (when
// `with_tc`) as vertical lines with key entries
std::string ErrorSetup(const RunData& run, bool with_tc, bool with_lower_bound,
                       std::vector<std::string>* curves) {
  std::string b;
  b += "set logscale y\nset format y \"10^{%L}\"\n";
  b += "set ylabel \"error E(t) / E_0  (E = max_i max(|ω_R - q_{r,R}|, |ω_L - q_{r,L}|))\"\n";
  b += "set key outside right top spacing 1.1\n";
  b += "set object 1 rect from graph 0, graph 0 to graph 1, first " + Num(run.tol) +
       " fillcolor rgb \"#2ca02c\" fillstyle solid 0.15 noborder behind\n";
  curves->push_back(Num(run.tol) + " with lines lc rgb \"#2ca02c\" dt 2 lw 1.5 title " +
                    Quote("tol band E/E_0 ≤ " + Fmt("%g", run.tol)));
  if (with_lower_bound && run.lower_bound_s > 0.0) {
    b += VerticalLine(run.lower_bound_s, "lc rgb \"#d62728\" dt 2 lw 2");
    curves->push_back("NaN with lines lc rgb \"#d62728\" dt 2 lw 2 title " +
                      Quote("T* = " + Fmt("%.4g", run.lower_bound_s) + " s (lower bound)"));
  }
  if (with_tc && run.convergence_time_s) {
    b += VerticalLine(*run.convergence_time_s, "lc \"black\" dt 4 lw 1.5");
    curves->push_back("NaN with lines lc \"black\" dt 4 lw 1.5 title " +
                      Quote("t_c = " + Fmt("%.4g", *run.convergence_time_s) + " s"));
  }
  return b;
}

Figure ErrorFigure(const RunData& run) {
  Figure f;
  f.name = "error";
  f.data_files.push_back({"error.dat", ErrorData(run)});
  std::vector<std::string> curves = {
      "\"error.dat\" using 1:2 with lines lc 1 lw 1.5 title \"E(t) / E_0\""};
  f.body += LineStyles();
  f.body += "set title " +
            Quote(RunTitle(run, "consensus error") +
                  (run.convergence_time_s ? std::string("") : std::string(", not converged"))) +
            " noenhanced\n";
  f.body += TimeAxis(run);
  f.body += ErrorSetup(run, true, true, &curves);
  f.body += "plot ";
  for (std::size_t c = 0; c < curves.size(); ++c) f.body += (c ? ", \\\n     " : "") + curves[c];
  f.body += "\n";
  return f;
}

// F(t) is drawn on a log axis; values below this fraction of the band are lifted to it (a run
// started at its slots has F = 0 exactly at t = 0)
constexpr double kFormationLogFloor = 1e-4;

// t and F(t) (m) at each logged time, thinned like every curve; the values as computed, the log
// axis's floor applied in the plot command only
std::string FormationErrorData(const RunData& run) {
  std::string out = "# t F(t) (m), F = max_i ||p_i - s_i||\n";
  const std::size_t n = run.formation_error.size();
  const std::size_t stride = Stride(n);
  for (std::size_t k = 0; k < n; k += stride) {
    const std::size_t row = (k + stride >= n) ? n - 1 : k;
    out += Num(run.error_t_s[row]) + " " + Num(run.formation_error[row]) + "\n";
    if (row == n - 1) break;
  }
  return out;
}

// F(t) on a log axis with the settle band and the settle time t_f (ALGORITHM.md section 9)
Figure FormationErrorFigure(const RunData& run) {
  const FormationSummary& fs = *run.formation;
  Figure f;
  f.name = "formation_error";
  f.data_files.push_back({"formation_error.dat", FormationErrorData(run)});
  const std::string floor = Num(kFormationLogFloor * fs.tol_m);
  std::vector<std::string> curves = {"\"formation_error.dat\" using 1:($2 > " + floor + " ? $2 : " +
                                     floor + ") with lines lc 1 lw 1.5 title \"F(t)\""};
  std::string& b = f.body;
  b += LineStyles();
  b += "set title " +
       Quote(RunTitle(run, "formation error") +
             (fs.settle_time ? std::string("") : std::string(", never settled"))) +
       " noenhanced\n";
  b += TimeAxis(run);
  b += "set logscale y\nset format y \"10^{%L}\"\n";
  b += "set ylabel \"formation error F(t) (m)  (F = max_i ||p_i - s_i||)\"\n";
  b += "set key outside right top spacing 1.1\n";
  b += "set object 1 rect from graph 0, graph 0 to graph 1, first " + Num(fs.tol_m) +
       " fillcolor rgb \"#2ca02c\" fillstyle solid 0.15 noborder behind\n";
  curves.push_back(Num(fs.tol_m) + " with lines lc rgb \"#2ca02c\" dt 2 lw 1.5 title " +
                   Quote("tol band F ≤ " + Fmt("%g", fs.tol_m) + " m"));
  if (fs.settle_time) {
    b += VerticalLine(*fs.settle_time, "lc \"black\" dt 4 lw 1.5");
    curves.push_back("NaN with lines lc \"black\" dt 4 lw 1.5 title " +
                     Quote("settled t_f = " + Fmt("%.4g", *fs.settle_time) + " s"));
  }
  b += "plot ";
  for (std::size_t c = 0; c < curves.size(); ++c) b += (c ? ", \\\n     " : "") + curves[c];
  b += "\n";
  return f;
}

// the robots' paths (solid) over their slots' paths (dashed), one colour per robot, equal axes
Figure FormationPathsFigure(const RunData& run) {
  Figure f;
  f.name = "formation_paths";
  std::string data;
  for (std::size_t i = 0; i < run.robots.size(); ++i) {
    const RobotSeries& s = run.robots[i];
    data += "# robot " + std::to_string(i) + ": x y sx sy (m)\n";
    const std::size_t n = s.t_s.size();
    const std::size_t stride = Stride(n);
    for (std::size_t k = 0; k < n; k += stride) {
      const std::size_t row = (k + stride >= n) ? n - 1 : k;
      data +=
          Num(s.x[row]) + " " + Num(s.y[row]) + " " + Num(s.sx[row]) + " " + Num(s.sy[row]) + "\n";
      if (row == n - 1) break;
    }
    data += "\n\n";
  }
  f.data_files.push_back({"formation_paths.dat", data});
  std::string& b = f.body;
  b += LineStyles();
  b += "set title " + Quote(RunTitle(run, "paths over their slots")) + " noenhanced\n";
  b += "set size ratio -1\n";
  b += "set xlabel \"x (m)\"\nset ylabel \"y (m)\"\n";
  b += "set key outside right top spacing 1.1\n";
  const bool name_robots = run.n_robots <= kMaxRobotsInKey;
  // every slot's path first, so that the robots' paths lie over them
  std::vector<std::string> curves;
  for (int i = 0; i < run.n_robots; ++i) {
    curves.push_back((i == 0 ? Quote("formation_paths.dat") : std::string("''")) + " index " +
                     std::to_string(i) + " using 3:4 with lines lc " + std::to_string(i % 10 + 1) +
                     " dt 2 notitle");
  }
  for (int i = 0; i < run.n_robots; ++i) {
    const std::string lc = " lc " + std::to_string(i % 10 + 1);
    const std::string source = "'' index " + std::to_string(i);
    curves.push_back(source + " using 1:2 with lines" + lc + " dt 1 lw 1.5 " +
                     (name_robots ? "title " + Quote("robot " + std::to_string(i)) : "notitle"));
    // where each robot starts
    curves.push_back(source + " every ::0::0 using 1:2 with points" + lc + " pt 7 ps 1 notitle");
  }
  curves.push_back("NaN with lines lc \"black\" dt 1 title \"robot (solid, dot: start)\"");
  curves.push_back("NaN with lines lc \"black\" dt 2 title \"its slot (dashed)\"");
  b += "plot ";
  for (std::size_t c = 0; c < curves.size(); ++c) b += (c ? ", \\\n     " : "") + curves[c];
  b += "\n";
  return f;
}

core::Result<std::vector<std::filesystem::path>> PlotRun(const RunData& run,
                                                         const std::filesystem::path& out_dir,
                                                         const PlotOptions& options) {
  std::vector<Figure> figures = {WheelSpeedsFigure(run), WheelAccelFigure(run), TorqueFigure(run)};
  // E(t)/E0 is undefined when the team starts at consensus
  if (run.E0 > 0) figures.push_back(ErrorFigure(run));
  if (run.has_slip) figures.push_back(SlipFigure(run));
  if (run.formation) {
    figures.push_back(FormationErrorFigure(run));
    figures.push_back(FormationPathsFigure(run));
  }
  std::vector<std::filesystem::path> pngs;
  for (const Figure& f : figures) {
    auto png = Render(f, out_dir, options);
    if (!png) return png.error();
    pngs.push_back(*png);
  }
  return pngs;
}

// one run of an overlay: its data, its key label and its dash pattern
struct Layer {
  std::string tag;  ///< subfolder name, used in data file names
  std::string label;
  std::string dash;
  RunData run;
};

// figure 8's four panels (left and right wheel speed and acceleration), every layer overlaid
Figure OverlayWheelsFigure(const std::string& name, const std::string& title,
                           const std::vector<Layer>& layers) {
  Figure f;
  f.name = name;
  for (const Layer& l : layers) {
    f.data_files.push_back(
        {name + "_" + l.tag + ".dat", RobotBlocks(l.run, {&RobotSeries::wL, &RobotSeries::wR,
                                                          &RobotSeries::aL, &RobotSeries::aR})});
  }
  struct Panel {
    const char* title;
    const char* ylabel;
    int column;
  };
  static const Panel kPanels[] = {{"(a) left wheel speeds", "ω_L (rad/s)", 2},
                                  {"(b) right wheel speeds", "ω_R (rad/s)", 3},
                                  {"(c) left wheel accelerations", "dω_L/dt (rad/s^2)", 4},
                                  {"(d) right wheel accelerations", "dω_R/dt (rad/s^2)", 5}};
  std::string& b = f.body;
  b += LineStyles();
  b += "set multiplot layout 2,2 title " + Quote(title) + " noenhanced font \",11\"\n";
  b += "set xlabel \"time t (s)\" offset 0,0.5\n";
  b += "set key top right font \",8\" spacing 0.9\n";
  const RunData& first = layers.front().run;
  double t1 = 0;
  for (const Layer& l : layers) t1 = std::max(t1, l.run.error_t_s.back());
  b += "set xrange [" + Num(first.error_t_s.front()) + ":" + Num(t1) + "]\n";
  for (int p = 0; p < 4; ++p) {
    const Panel& panel = kPanels[p];
    b += "set title " + Quote(panel.title) + "\n";
    b += "set ylabel " + Quote(panel.ylabel) + " offset 1,0\n";
    // only the first panel has a key: the dash per layer; colour is the robot, as in every panel
    if (p == 0) {
      b += "set key\n";
    } else {
      b += "unset key\n";
    }
    std::vector<std::string> curves;
    for (const Layer& l : layers) {
      const std::string data = Quote(name + "_" + l.tag + ".dat");
      for (int i = 0; i < l.run.n_robots; ++i) {
        curves.push_back(data + " index " + std::to_string(i) +
                         " using 1:" + std::to_string(panel.column) + " with lines lc " +
                         std::to_string(i % 10 + 1) + " dt " + l.dash + " notitle");
      }
    }
    for (const Layer& l : layers) {
      curves.push_back("NaN with lines lc \"black\" dt " + l.dash + " title " + Quote(l.label) +
                       " noenhanced");
    }
    curves.push_back("NaN with lines lc \"white\" title \"colour: robot\"");
    b += "plot ";
    for (std::size_t c = 0; c < curves.size(); ++c) b += (c ? ", \\\n     " : "") + curves[c];
    b += "\n";
  }
  b += "unset multiplot\n";
  return f;
}

// E(t)/E0 of every layer on one log axis, with the first layer's tol band, and T* as one line
// when the layers share it (else each curve's key gives its own: runs of different tau_max or
// wheel inertia)
Figure OverlayErrorFigure(const std::string& name, const std::string& title,
                          const std::vector<Layer>& layers) {
  Figure f;
  f.name = name;
  const double bound = layers.front().run.lower_bound_s;
  const bool one_bound = std::all_of(layers.begin(), layers.end(), [&](const Layer& l) {
    return std::abs(l.run.lower_bound_s - bound) <= 1e-9 * std::abs(bound);
  });
  std::vector<std::string> curves;
  int colour = 1;
  for (const Layer& l : layers) {
    if (l.run.E0 <= 0) continue;
    const std::string data = name + "_" + l.tag + ".dat";
    f.data_files.push_back({data, ErrorData(l.run)});
    std::string label = l.label;
    label += l.run.convergence_time_s ? ": t_c = " + Fmt("%.4g", *l.run.convergence_time_s) + " s"
                                      : std::string(": not converged");
    if (!one_bound) label += ", T* = " + Fmt("%.4g", l.run.lower_bound_s) + " s";
    curves.push_back(Quote(data) + " using 1:2 with lines lc " + std::to_string(colour++) + " dt " +
                     l.dash + " lw 2 title " + Quote(label) + " noenhanced");
  }
  const RunData& first = layers.front().run;
  f.body += LineStyles();
  f.body += "set title " + Quote(title) + " noenhanced\n";
  double t1 = 0;
  for (const Layer& l : layers) t1 = std::max(t1, l.run.error_t_s.back());
  f.body += "set xlabel \"time t (s)\"\nset xrange [" + Num(first.error_t_s.front()) + ":" +
            Num(t1) + "]\n";
  f.body += ErrorSetup(first, false, one_bound, &curves);
  f.body += "plot ";
  for (std::size_t c = 0; c < curves.size(); ++c) f.body += (c ? ", \\\n     " : "") + curves[c];
  f.body += "\n";
  return f;
}

// the dash that figure 8 gives each law: dashed baseline, solid time-optimal
std::string LawDash(const std::string& law, int fallback) {
  const model::LawInfo* row = model::FindByName(model::kLaws, law);
  if (row && !row->plot_dash.empty()) return std::string(row->plot_dash);
  return std::to_string(5 + fallback % 4);
}

// the law table's order (its overlay_rank); a plugin's law with the last rank
int LawOrder(const std::string& law) {
  const model::LawInfo* row = model::FindByName(model::kLaws, law);
  return row ? row->overlay_rank : model::kPluginOverlayRank;
}

bool IsRunDir(const std::filesystem::path& dir) {
  std::error_code ec;
  return io::HasTrace(dir) && std::filesystem::is_regular_file(io::In(dir, io::kSummaryFile), ec);
}

// the subfolders of `dir` that are run folders, sorted by name
std::vector<std::filesystem::path> RunSubfolders(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> subs;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_directory(ec) && IsRunDir(entry.path())) subs.push_back(entry.path());
  }
  std::sort(subs.begin(), subs.end());
  return subs;
}

// an overlay compares runs of one team: same robot count, and for a laws folder the same world
core::Status CheckSameTeam(const std::vector<Layer>& layers, bool same_world) {
  for (const Layer& l : layers) {
    if (same_world && l.run.world != layers.front().run.world) {
      return core::BadInput(io::In(l.run.dir, io::kSummaryFile).string(), 0, "world",
                            "this run is of world " + l.run.world + " but " +
                                layers.front().run.dir.string() + " is of world " +
                                layers.front().run.world +
                                "; a folder of runs overlays one world under different laws");
    }
    if (l.run.n_robots != layers.front().run.n_robots) {
      return core::BadInput(io::In(l.run.dir, io::kSummaryFile).string(), 0, "n_robots",
                            "this run has " + std::to_string(l.run.n_robots) + " robots but " +
                                layers.front().run.dir.string() + " has " +
                                std::to_string(layers.front().run.n_robots) +
                                "; an overlay needs runs of the same world");
    }
  }
  return core::Ok{};
}

core::Status AppendAll(const core::Result<std::vector<std::filesystem::path>>& more,
                       std::vector<std::filesystem::path>* pngs) {
  if (!more) return more.error();
  pngs->insert(pngs->end(), more->begin(), more->end());
  return core::Ok{};
}

}  // namespace

core::Result<FolderKind> ClassifyFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return core::BadInput(dir.string(), 0, "",
                          "no such folder (expected a run folder or a "
                          "folder of runs)");
  }
  if (io::HasTrace(dir)) return FolderKind::kRun;
  if (IsRunDir(dir / model::kCompareVariants.front().name) &&
      IsRunDir(dir / model::kCompareVariants.back().name)) {
    return FolderKind::kCompare;
  }
  if (!RunSubfolders(dir).empty()) return FolderKind::kLaws;
  return core::BadInput(dir.string(), 0, "",
                        "no trace.csv here and no run subfolders (folders holding trace.csv and "
                        "summary.json); make one with `tocsim run WORLD --out " +
                            dir.string() + "`");
}

core::Result<std::vector<std::filesystem::path>> PlotFolder(const std::filesystem::path& dir,
                                                            const std::filesystem::path& out_dir,
                                                            const PlotOptions& options) {
  auto kind = ClassifyFolder(dir);
  if (!kind) return kind.error();
  // fail early, before reading large traces, when gnuplot is missing
  if (auto g = FindGnuplot(options.gnuplot); !g) return g.error();

  if (*kind == FolderKind::kRun) {
    auto run = LoadRun(dir);
    if (!run) return run.error();
    if (options.t_max_s) TrimToTime(&*run, *options.t_max_s);
    return PlotRun(*run, out_dir, options);
  }

  // the layers: compare folders in a fixed order, law folders baseline first
  std::vector<Layer> layers;
  if (*kind == FolderKind::kCompare) {
    for (const model::EngineVariant& v : model::kCompareVariants) {
      const std::filesystem::path sub = dir / v.name;
      if (!IsRunDir(sub)) continue;
      auto run = LoadRun(sub);
      if (!run) return run.error();
      if (options.t_max_s) TrimToTime(&*run, *options.t_max_s);
      layers.push_back(
          {std::string(v.name), std::string(v.label), std::string(v.plot_dash), std::move(*run)});
    }
  } else {
    int index = 0;
    for (const std::filesystem::path& sub : RunSubfolders(dir)) {
      auto run = LoadRun(sub);
      if (!run) return run.error();
      if (options.t_max_s) TrimToTime(&*run, *options.t_max_s);
      const std::string tag = sub.filename().string();
      std::string label = run->law + " (" + tag + ")";
      if (tag == run->law) label = run->law;
      const std::string dash = LawDash(run->law, index++);
      layers.push_back({tag, label, dash, std::move(*run)});
    }
    std::stable_sort(layers.begin(), layers.end(), [](const Layer& a, const Layer& b) {
      return LawOrder(a.run.law) < LawOrder(b.run.law);
    });
  }
  if (auto s = CheckSameTeam(layers, *kind == FolderKind::kLaws); !s) return s.error();

  // each run's own plots in a subfolder, then the overlays
  std::vector<std::filesystem::path> pngs;
  for (const Layer& l : layers) {
    if (auto s = AppendAll(PlotRun(l.run, out_dir / l.tag, options), &pngs); !s) return s.error();
  }
  if (layers.size() >= 2) {
    const RunData& first = layers.front().run;
    const bool compare = *kind == FolderKind::kCompare;
    const std::string prefix = compare ? "compare" : "laws";
    const std::string what =
        compare ? "ideal model vs rigid bodies (law " + first.law + ")" : "laws compared";
    const std::string team = " (" + std::to_string(first.n_robots) + " robots)";
    const Figure figures[] = {
        OverlayWheelsFigure(prefix + "_wheels", first.world + ": " + what + team, layers),
        OverlayErrorFigure(prefix + "_error", first.world + ": consensus error, " + what + team,
                           layers)};
    for (const Figure& f : figures) {
      auto png = Render(f, out_dir, options);
      if (!png) return png.error();
      pngs.push_back(*png);
    }
  }
  return pngs;
}

core::Result<std::filesystem::path> WriteBarChart(const std::vector<BarRow>& rows,
                                                  const BarChartLabels& labels,
                                                  const std::filesystem::path& png_path,
                                                  const PlotOptions& options) {
  TOCSIM_CHECK(!rows.empty());
  TOCSIM_CHECK(png_path.extension() == ".png");
  // groups and laws in order of first appearance
  std::vector<std::string> groups, laws;
  const auto index_of = [](std::vector<std::string>* names, const std::string& name) {
    auto it = std::find(names->begin(), names->end(), name);
    if (it == names->end()) {
      names->push_back(name);
      return static_cast<int>(names->size()) - 1;
    }
    return static_cast<int>(it - names->begin());
  };
  for (const BarRow& r : rows) {
    index_of(&groups, r.group);
    index_of(&laws, r.law);
  }

  // one data block per law: x, box width, t_c (NaN when none), T*, and whether it converged;
  // a cluster of bars spans 0.8 of the unit between groups
  const double width = 0.8 / static_cast<double>(laws.size());
  std::vector<std::string> blocks(laws.size());
  double y_max = 0;
  bool any_not_converged = false;
  for (const BarRow& r : rows) {
    const int g = index_of(&groups, r.group);
    const int l = index_of(&laws, r.law);
    const double x = g + (l - 0.5 * (static_cast<double>(laws.size()) - 1.0)) * width;
    const double tc = r.convergence_time_s ? *r.convergence_time_s : std::nan("");
    if (!r.convergence_time_s) any_not_converged = true;
    blocks[static_cast<std::size_t>(l)] += Num(x) + " " + Num(width) + " " + Num(tc) + " " +
                                           Num(r.lower_bound_s) + " " +
                                           (r.convergence_time_s ? "1" : "0") + "\n";
    if (r.convergence_time_s) y_max = std::max(y_max, *r.convergence_time_s);
    y_max = std::max(y_max, r.lower_bound_s);
  }
  if (!(y_max > 0)) y_max = 1;
  std::string data = "# x width t_c T* converged (one block per law)\n";
  for (std::size_t l = 0; l < laws.size(); ++l) {
    data += "# law " + laws[l] + "\n" + blocks[l] + "\n\n";
  }

  Figure f;
  f.name = png_path.stem().string();
  const std::string data_name = f.name + ".dat";
  f.data_files.push_back({data_name, data});
  std::string& b = f.body;
  b += LineStyles();
  b += "set title " +
       Quote(labels.title + (any_not_converged ? "  (n.c.: did not converge in the run)" : "")) +
       " noenhanced\n";
  b += "set xlabel " + Quote(labels.x_label) + " noenhanced\n";
  b += "set ylabel \"convergence time t_c (s)\"\n";
  b += "set xrange [-0.6:" + Num(static_cast<double>(groups.size()) - 0.4) + "]\n";
  // a log axis when the bars span more than a decade and a half (a slow baseline beside fast laws)
  double y_min = y_max;
  for (const BarRow& r : rows) {
    if (r.convergence_time_s && *r.convergence_time_s > 0)
      y_min = std::min(y_min, *r.convergence_time_s);
    if (r.lower_bound_s > 0) y_min = std::min(y_min, r.lower_bound_s);
  }
  if (y_max / y_min > 30.0) {
    b += "set logscale y\nset yrange [" + Num(0.5 * y_min) + ":" + Num(2.0 * y_max) + "]\n";
  } else {
    b += "set yrange [0:" + Num(1.15 * y_max) + "]\n";
  }
  b += "set grid noxtics ytics\n";
  b += "set xtics (";
  for (std::size_t g = 0; g < groups.size(); ++g) {
    b += (g ? ", " : "") + Quote(groups[g]) + " " + std::to_string(g);
  }
  b += ") noenhanced\n";
  b += "set key outside right top\n";
  b += "set style fill solid 0.8 border rgb \"black\"\n";
  std::vector<std::string> curves;
  for (std::size_t l = 0; l < laws.size(); ++l) {
    curves.push_back((l == 0 ? Quote(data_name) : std::string("''")) + " index " +
                     std::to_string(l) + " using 1:3:2 with boxes lc " +
                     std::to_string(static_cast<int>(l) % 10 + 1) + " title " + Quote(laws[l]) +
                     " noenhanced");
  }
  for (std::size_t l = 0; l < laws.size(); ++l) {
    // T* as a black bar across each box; "n.c." where a run did not converge
    curves.push_back("'' index " + std::to_string(l) +
                     " using ($1-$2/2):4:2:(0) with vectors nohead lc \"black\" lw 3 " +
                     (l == 0 ? std::string("title \"T* (lower bound)\"") : std::string("notitle")));
    curves.push_back("'' index " + std::to_string(l) +
                     " using 1:($5 < 0.5 ? 0 : NaN):(\"n.c.\") with labels offset 0,0.8 notitle");
  }
  b += "plot ";
  for (std::size_t c = 0; c < curves.size(); ++c) b += (c ? ", \\\n     " : "") + curves[c];
  b += "\n";

  const std::filesystem::path out_dir =
      png_path.parent_path().empty() ? std::filesystem::path(".") : png_path.parent_path();
  return Render(f, out_dir, options);
}

namespace {

// a key that leaves the plot its width: inside the frame for a few lines, below it for more
std::string KeyPlacement(std::size_t lines) {
  return lines <= 4 ? "set key inside top left box opaque noenhanced\n"
                    : "set key below maxrows 4 noenhanced\n";
}

// title, axis titles, grid, key and scales of a plot of `lines` lines
std::string Axes(const LinePlotLabels& labels, std::size_t lines) {
  std::string b;
  b += "set title " + Quote(labels.title) + " noenhanced\n";
  b += "set xlabel " + Quote(labels.x_label) + " noenhanced\n";
  b += "set ylabel " + Quote(labels.y_label) + " noenhanced\n";
  b += "set grid\n" + KeyPlacement(lines);
  // a log axis autoscaled to whole decades wastes most of the plot: fixed to the data instead
  if (labels.log_x) b += "set logscale x\nset autoscale xfix\n";
  if (labels.log_y) b += "set logscale y\nset autoscale yfix\n";
  return b;
}

}  // namespace

core::Result<std::filesystem::path> WriteErrorBarPlot(const std::vector<ErrorBarSeries>& series,
                                                      const LinePlotLabels& labels,
                                                      const std::filesystem::path& png_path,
                                                      const PlotOptions& options) {
  TOCSIM_CHECK(png_path.extension() == ".png");
  // one data block per series: x, y, half-width (0 when there is none)
  Figure f;
  f.name = png_path.stem().string();
  const std::string data_name = f.name + ".dat";
  std::string data = "# x y ci_half_width (one block per series)\n";
  for (const ErrorBarSeries& s : series) {
    data += "# " + s.label + "\n";
    for (const ErrorBarPoint& p : s.points) {
      data += Num(p.x) + " " + Num(p.y) + " " + Num(p.half_width.value_or(0.0)) + "\n";
    }
    data += "\n\n";
  }
  f.data_files.push_back({data_name, data});
  std::string& b = f.body;
  b += LineStyles() + Axes(labels, series.size());
  b += "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  b += "plot ";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const ErrorBarSeries& s = series[k];
    const std::string source =
        (k == 0 ? Quote(data_name) : std::string("''")) + " index " + std::to_string(k);
    b += std::string(k ? ", \\\n     " : "") + source;
    if (s.bound) {
      const std::string lc =
          s.colour_of < 0 ? std::string("\"black\"") : std::to_string(s.colour_of % 10 + 1);
      b +=
          " using 1:2 with lines lc " + lc + " dt 2 lw 1.5 title " + Quote(s.label) + " noenhanced";
    } else {
      b += " using 1:2:3 with yerrorlines lc " + std::to_string(static_cast<int>(k) % 10 + 1) +
           " pt 7 title " + Quote(s.label) + " noenhanced";
    }
  }
  b += "\n";
  const std::filesystem::path out_dir =
      png_path.parent_path().empty() ? std::filesystem::path(".") : png_path.parent_path();
  return Render(f, out_dir, options);
}

core::Result<std::filesystem::path> WriteBandPlot(const std::vector<BandSeries>& series,
                                                  const LinePlotLabels& labels,
                                                  const std::filesystem::path& png_path,
                                                  const PlotOptions& options) {
  TOCSIM_CHECK(png_path.extension() == ".png");
  Figure f;
  f.name = png_path.stem().string();
  const std::string data_name = f.name + ".dat";
  // one block per series: t, mean, lo, hi, thinned to kMaxPointsPerCurve rows (the last kept);
  // a log axis cannot show zero: values are lifted to kLogFloor there
  const auto y = [&](double v) { return labels.log_y ? std::max(v, kLogFloor) : v; };
  std::string data = "# t mean lo hi (one block per series)\n";
  for (const BandSeries& s : series) {
    TOCSIM_CHECK(s.mean.size() == s.t.size() && s.lo.size() == s.t.size() &&
                 s.hi.size() == s.t.size());
    data += "# " + s.label + "\n";
    const std::size_t n = s.t.size(), stride = Stride(n);
    for (std::size_t k = 0; k < n; k += stride) {
      const std::size_t row = (k + stride >= n) ? n - 1 : k;
      data += Num(s.t[row]) + " " + Num(y(s.mean[row])) + " " + Num(y(s.lo[row])) + " " +
              Num(y(s.hi[row])) + "\n";
      if (row == n - 1) break;
    }
    data += "\n\n";
  }
  f.data_files.push_back({data_name, data});
  std::string& b = f.body;
  b += LineStyles() + Axes(labels, series.size());
  if (labels.log_y) {
    // fitted to the means: a band whose lower edge is at or below zero (two seeds far apart: the
    // t quantile is 12.7) runs off the bottom instead of stretching the axis down to kLogFloor
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const BandSeries& s : series) {
      for (const double m : s.mean) {
        if (m <= kLogFloor) continue;
        lo = std::min(lo, m);
        hi = std::max(hi, m);
      }
    }
    if (hi > 0.0) b += "set yrange [" + Num(0.5 * lo) + ":" + Num(2.0 * hi) + "]\n";
    b += "set format y \"10^{%L}\"\n";
  }
  b += "set style fill transparent solid 0.2 noborder\n";
  b += "plot ";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::string lc = std::to_string(static_cast<int>(k) % 10 + 1);
    const std::string source =
        (k == 0 ? Quote(data_name) : std::string("''")) + " index " + std::to_string(k);
    b += std::string(k ? ", \\\n     " : "") + source + " using 1:3:4 with filledcurves lc " + lc +
         " notitle, \\\n     '' index " + std::to_string(k) + " using 1:2 with lines lc " + lc +
         " lw 1.5 title " + Quote(series[k].label) + " noenhanced";
  }
  b += "\n";
  const std::filesystem::path out_dir =
      png_path.parent_path().empty() ? std::filesystem::path(".") : png_path.parent_path();
  return Render(f, out_dir, options);
}

core::Result<std::pair<std::vector<double>, std::vector<double>>> RelativeError(
    const std::filesystem::path& dir) {
  auto run = LoadRun(dir);
  if (!run) return run.error();
  std::vector<double> rel(run->error.size());
  for (std::size_t k = 0; k < rel.size(); ++k) rel[k] = run->E0 > 0 ? run->error[k] / run->E0 : 0.0;
  return std::pair{std::move(run->error_t_s), std::move(rel)};
}

}  // namespace tocsim::plot

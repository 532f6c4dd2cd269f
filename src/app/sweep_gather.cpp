// `tocsim sweep --gather DIR`: sweep.csv, timing.csv, sweep.md and plots/ from the run folders
// of a sweep, whichever backend made them (sweep.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "app/progress.h"
#include "app/student_t.h"
#include "app/sweep.h"
#include "core/atomic_file.h"
#include "io/run_folder.h"
#include "io/trace_writer.h"
#include "io/world_reader.h"
#include "io/world_schema.h"
#include "plot/plot.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

// the summary's scalars in sweep.csv, in column order: the column's name and the summary's field
constexpr std::pair<const char*, const char*> kColumns[] = {
    {"convergence_time", "convergence_time"},
    {"lower_bound", "lower_bound"},
    {"optimality_ratio", "optimality_ratio"},
    {"saturated_fraction", "saturated_fraction"},
    {"max_abs_torque", "max_abs_torque"},
    {"final_error", "final_error"},
    {"slip_max", "slip.max"}};

struct RunRow {
  enum class Status { kOk, kFailed, kMissing } status = Status::kMissing;
  std::vector<std::optional<double>> values;  ///< per kColumns
  bool formation = false;                     ///< the summary has a formation block
  std::optional<double> formation_settle, formation_final;
  std::optional<double> relay_bound;  ///< T_d (s), drawn beside t_c; not a sweep.csv column
  std::string message;
  std::optional<double> wall_s, cpu_s;
  std::vector<std::string> warning_kinds;  ///< each kind of warning the run had, once
  bool noisy = false;                      ///< its world had noise: its seed made a difference
};

RunRow ReadRun(const fs::path& folder) {
  RunRow row;
  if (const std::optional<RunTiming> timing = ReadRunTiming(folder)) {
    row.wall_s = timing->wall_s;
    row.cpu_s = timing->cpu_s;
  }
  // a run that stopped at run time has a summary up to the stop and an error: it failed
  if (std::ifstream in(io::In(folder, io::kErrorFile)); in) {
    std::getline(in, row.message);
    row.status = RunRow::Status::kFailed;
    return row;
  }
  if (auto j = io::Summary::Read(folder)) {
    for (const auto& [column, field] : kColumns) row.values.push_back(j->Number(field));
    row.relay_bound = j->Number("relay_bound");
    if (j->Has("formation.tol")) {
      row.formation = true;
      row.formation_settle = j->Number("formation.settle_time");
      row.formation_final = j->Number("formation.final_error_m");
    }
    row.noisy = j->Number("noise.speed_std").value_or(0.0) > 0.0 ||
                j->Number("noise.torque_std").value_or(0.0) > 0.0 || j->Has("noise.pose_std");
    for (const model::Warning& w : j->Warnings()) {
      if (std::find(row.warning_kinds.begin(), row.warning_kinds.end(), w.kind) ==
          row.warning_kinds.end()) {
        row.warning_kinds.push_back(w.kind);
      }
    }
    row.status = RunRow::Status::kOk;
  }
  return row;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Number(const std::optional<double>& v) {
  std::string out;
  if (v) io::AppendNumber(&out, *v);
  return out;
}

// the seed a run used: the sweep's, an axis's, or the base world's own (from its summary)
std::string SeedOf(const io::SweepSpec& spec, const io::SweepRun& r, const fs::path& folder) {
  if (!spec.seeds.empty()) return std::to_string(spec.seeds[r.seed_index]);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (spec.axes[a].kind == io::SweepAxis::Kind::kKey && spec.axes[a].key == "noise.seed") {
      return spec.axes[a].values[r.value_index[a]];
    }
  }
  if (auto j = io::Summary::Read(folder); j && j->Unsigned("noise.seed")) {
    return std::to_string(*j->Unsigned("noise.seed"));
  }
  // a failed run: the seed its world says
  auto spec_of_run =
      io::ReadWorldSpecFile(io::WorldOf(spec, r.run), io::PointOverrides(spec, r.run));
  return spec_of_run ? std::to_string(spec_of_run->noise.seed) : "";
}

std::string SweepCsv(const io::SweepSpec& spec, const fs::path& dir,
                     const std::vector<RunRow>& rows) {
  std::string out = "run";
  for (const io::SweepAxis& a : spec.axes) out += "," + CsvField(a.key);
  out += ",seed,status";
  for (const auto& [column, field] : kColumns) out += std::string(",") + column;
  // formation studies: F's settle time and final value (ALGORITHM.md section 9)
  const bool formation =
      std::any_of(rows.begin(), rows.end(), [](const RunRow& row) { return row.formation; });
  if (formation) out += ",formation_settle_time,formation_final_error";
  out += ",message\n";
  for (std::uint64_t run = 0; run < rows.size(); ++run) {
    const RunRow& row = rows[run];
    if (row.status == RunRow::Status::kMissing) continue;
    const io::SweepRun r = io::DecomposeRun(spec, run);
    out += std::to_string(run);
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      out += ',';
      out += CsvField(spec.axes[a].values[r.value_index[a]]);
    }
    out += "," + SeedOf(spec, r, RunFolder(dir, spec, run));
    out += row.status == RunRow::Status::kOk ? ",ok" : ",failed";
    for (std::size_t c = 0; c < std::size(kColumns); ++c) {
      out += ',';
      if (row.status == RunRow::Status::kOk) out += Number(row.values[c]);
    }
    if (formation) {
      const bool ok = row.status == RunRow::Status::kOk;
      out += "," + (ok ? Number(row.formation_settle) : std::string());
      out += "," + (ok ? Number(row.formation_final) : std::string());
    }
    out += "," + CsvField(row.message) + "\n";
  }
  return out;
}

std::string TimingCsv(const std::vector<RunRow>& rows) {
  std::string out = "run,status,wall_s,cpu_s\n";
  for (std::size_t run = 0; run < rows.size(); ++run) {
    if (rows[run].status == RunRow::Status::kMissing) continue;
    out += std::to_string(run) + (rows[run].status == RunRow::Status::kOk ? ",ok," : ",failed,") +
           Number(rows[run].wall_s) + "," + Number(rows[run].cpu_s) + "\n";
  }
  return out;
}

// the runs of one point (all axes) over its seeds
struct PointStats {
  int runs = 0, failed = 0, converged = 0;
  std::vector<double> t_c, ratio;
  std::vector<double> lower_bound, relay_bound;  ///< T* and T_d of its converged runs (s)
  std::vector<std::uint64_t> ok_runs;            ///< the runs that did not fail
};

std::vector<PointStats> Points(const io::SweepSpec& spec, const std::vector<RunRow>& rows) {
  std::vector<PointStats> points(spec.point_count());
  for (std::uint64_t run = 0; run < rows.size(); ++run) {
    const RunRow& row = rows[run];
    if (row.status == RunRow::Status::kMissing) continue;
    PointStats& p = points[run / spec.seeds_per_point()];
    ++p.runs;
    if (row.status == RunRow::Status::kFailed) {
      ++p.failed;
      continue;
    }
    p.ok_runs.push_back(run);
    if (row.values[0]) {
      ++p.converged;
      p.t_c.push_back(*row.values[0]);
      if (row.values[2]) p.ratio.push_back(*row.values[2]);
      if (row.values[1]) p.lower_bound.push_back(*row.values[1]);
      if (row.relay_bound) p.relay_bound.push_back(*row.relay_bound);
    }
  }
  return points;
}

std::string MeanCell(const std::vector<double>& v, bool ci) {
  if (v.empty()) return "-";
  const MeanCi m = MeanWithCi(v);
  char buf[64];
  if (!ci) {
    std::snprintf(buf, sizeof(buf), "%.4g", m.mean);
  } else if (m.half_width) {
    std::snprintf(buf, sizeof(buf), "+-%.2g", *m.half_width);
  } else {
    return "-";
  }
  return buf;
}

// "1 run", "8 runs"
std::string Count(std::uint64_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// "slip in 12 runs, tilt in 1 run (each run's summary.json says more)"
std::string WarningCounts(const GatherResult& g) {
  std::string out;
  for (const auto& [kind, runs] : g.warnings) {
    out += (out.empty() ? "" : ", ") + kind + " in " + Count(runs, "run");
  }
  return out + " (each run's summary.json says more)";
}

// seeds drive the noise and the values drawn at random: without either, every seed of a point
// repeats the same run
std::string SeedsWarning(const io::SweepSpec& spec) {
  return "the " + std::to_string(spec.seeds_per_point()) +
         " seeds of each point cannot change anything: no run has noise (noise.speed_std, "
         "noise.torque_std and noise.pose_std are 0) or values drawn at random, so each seed "
         "repeats the same run and the "
         "intervals are not over independent samples";
}

// the keys the points' worlds draw at random, robots[3].v as robots[].v, with each distribution,
// once each (io/world_random.h): then a point's seeds draw different values even without noise
std::vector<std::pair<std::string, std::string>> DrawnKeys(const fs::path& dir,
                                                           const io::SweepSpec& spec) {
  std::vector<std::pair<std::string, std::string>> out;
  std::map<std::string, std::string> texts;  // base world file -> its text
  for (std::uint64_t point = 0; point < spec.point_count(); ++point) {
    const std::uint64_t run = point * spec.seeds_per_point();
    const std::string path = io::WorldOf(spec, run);
    if (!texts.count(path)) texts[path] = BaseWorldText(dir, spec, run);
    auto world = io::ParseWorldSpec(texts[path], path, io::PointOverrides(spec, run));
    if (!world) continue;
    for (const model::DrawnValue& d : world->drawn) {
      std::string key = d.key;
      if (const std::size_t open = key.find('['), close = key.find(']');
          open != std::string::npos && close != std::string::npos && open < close) {
        key.erase(open + 1, close - open - 1);
      }
      const std::pair<std::string, std::string> entry{key, d.distribution};
      if (std::find(out.begin(), out.end(), entry) == out.end()) out.push_back(entry);
    }
  }
  return out;
}

// what the axes and seeds vary, and what the worlds draw at random
std::string StudyLines(const io::SweepSpec& spec, const GatherResult& g) {
  std::string md = "Varied:";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    md += std::string(a > 0 ? ";" : "") + " `" + spec.axes[a].key + "` (";
    for (std::size_t k = 0; k < spec.axes[a].values.size(); ++k) {
      md += (k > 0 ? ", " : "") + spec.axes[a].values[k];
    }
    md += ")";
  }
  if (!spec.seeds.empty()) {
    md += "; seeds (`noise.seed`) ";
    for (std::size_t k = 0; k < spec.seeds.size(); ++k) {
      md += (k > 0 ? ", " : "") + std::to_string(spec.seeds[k]);
    }
  }
  md += ".\n\n";
  if (!g.drawn.empty()) {
    md += "Drawn at random from each run's seed:";
    for (std::size_t k = 0; k < g.drawn.size(); ++k) {
      md += std::string(k > 0 ? ";" : "") + " `" + g.drawn[k].first + "` " + g.drawn[k].second;
    }
    md += ".\n\n";
  }
  return md;
}

// the failed runs grouped by their message, the commonest first
std::string FailureLines(const GatherResult& g) {
  if (g.failures.empty()) return "";
  std::vector<std::pair<std::string, std::vector<std::uint64_t>>> groups(g.failures.begin(),
                                                                         g.failures.end());
  std::stable_sort(groups.begin(), groups.end(),
                   [](const auto& a, const auto& b) { return a.second.size() > b.second.size(); });
  constexpr std::size_t kListed = 10;
  std::string md = "Failed runs by message:\n\n";
  for (const auto& [message, runs] : groups) {
    md += "- " + Count(runs.size(), "run") + " (";
    for (std::size_t k = 0; k < std::min(runs.size(), kListed); ++k) {
      char id[24];
      std::snprintf(id, sizeof id, "%04llu", static_cast<unsigned long long>(runs[k]));
      md += (k > 0 ? ", " : "") + std::string(id);
    }
    md += (runs.size() > kListed ? ", ...): " : "): ") + message + "\n";
  }
  return md + "\n";
}

std::string SweepMd(const io::SweepSpec& spec, const std::vector<PointStats>& points,
                    const GatherResult& g) {
  std::string md = "# Sweep " + spec.name + "\n\n";
  const bool worlds = !spec.axes.empty() && spec.axes.front().kind == io::SweepAxis::Kind::kWorld;
  md +=
      (worlds ? std::string("Base worlds: the axis `world`") : "Base world `" + spec.world + "`") +
      "; " + Count(spec.run_count(), "run") + " (" + Count(spec.point_count(), "point") + " x " +
      Count(spec.seeds_per_point(), "seed") + "): " + std::to_string(g.ok) + " ok, " +
      std::to_string(g.failed) + " failed" +
      (g.missing ? ", " + std::to_string(g.missing) + " not finished" : std::string()) + ".\n\n";
  md += StudyLines(spec, g) + FailureLines(g);
  if (!g.warnings.empty()) md += "Warnings: " + WarningCounts(g) + ".\n\n";
  if (g.seeds_change_nothing) md += "Warning: " + SeedsWarning(spec) + ".\n\n";
  md +=
      "Mean over the converged runs of each point; the interval is the 95 % Student-t confidence\n"
      "interval of the mean (none for a single run).\n\n|";
  for (const io::SweepAxis& a : spec.axes) md += " " + a.key + " |";
  md += " runs | failed | converged | t_c (s) | t_c 95 % CI | t_c / T* | t_c / T* 95 % CI |\n|";
  for (std::size_t k = 0; k < spec.axes.size() + 7; ++k) md += "---|";
  md += "\n";
  for (std::uint64_t point = 0; point < points.size(); ++point) {
    const io::SweepRun r = io::DecomposeRun(spec, point * spec.seeds_per_point());
    const PointStats& p = points[point];
    md += "|";
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      md += " " + spec.axes[a].values[r.value_index[a]] + " |";
    md += " " + std::to_string(p.runs) + " | " + std::to_string(p.failed) + " | " +
          std::to_string(p.converged) + " | " + MeanCell(p.t_c, false) + " | " +
          MeanCell(p.t_c, true) + " | " + MeanCell(p.ratio, false) + " | " +
          MeanCell(p.ratio, true) + " |\n";
  }
  return md;
}

std::optional<double> NumericValue(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string FileStem(const std::string& what, const std::string& key) {
  std::string out = what + "_vs_";
  for (const char c : key)
    out += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return out;
}

// an axis's title: its key and, from the world schema, its unit
std::string AxisTitle(const std::string& key) {
  const io::WorldKey* k = io::FindWorldKey(key);
  const std::string unit = k != nullptr ? std::string(io::UnitOf(*k)) : std::string();
  return unit.empty() ? key : key + " (" + unit + ")";
}

// positive values a decade or more apart: drawn on a log axis
bool SpansDecades(const std::vector<double>& v) {
  if (v.empty()) return false;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *lo > 0.0 && *hi >= 10.0 * *lo;
}

// "tau_max = 0.02, engine = bullet": the point's values of the axes that vary, except `skip`
std::string PointLabel(const io::SweepSpec& spec, const io::SweepRun& r, std::size_t skip) {
  std::string label;
  for (std::size_t b = 0; b < spec.axes.size(); ++b) {
    if (b == skip || spec.axes[b].values.size() < 2) continue;
    label += (label.empty() ? "" : ", ") + spec.axes[b].key + " = " +
             spec.axes[b].values[r.value_index[b]];
  }
  return label;
}

double Mean(const std::vector<double>& v) { return MeanWithCi(v).mean; }

// what one plot of a quantity against a numeric axis draws, per line of the other axes' values
struct AxisPlot {
  std::string stem, what, y_label;
  const std::vector<double> PointStats::*values;
  bool bounds;  ///< t_c: T* and the relay bound beside each line; t_c / T*: the line y = 1
};

void WritePlot(const std::vector<plot::ErrorBarSeries>& series, const plot::LinePlotLabels& labels,
               const fs::path& png, bool quiet, std::vector<fs::path>* pngs) {
  auto written = plot::WriteErrorBarPlot(series, labels, png, plot::PlotOptions{});
  if (!written) {
    if (!quiet)
      std::fprintf(stderr, "warning: no plot %s: %s\n", png.filename().c_str(),
                   written.error().ToString().c_str());
    return;
  }
  pngs->push_back(*written);
}

// the plot of `what` against numeric axis `a`: one line per combination of the other axes
void AxisFigure(const io::SweepSpec& spec, const std::vector<PointStats>& points, std::size_t a,
                const std::vector<double>& xs, const AxisPlot& what, const fs::path& dir,
                bool quiet, std::vector<fs::path>* pngs) {
  struct Line {
    plot::ErrorBarSeries mean, lower, relay;
  };
  std::map<std::vector<std::size_t>, Line> lines;
  for (std::uint64_t point = 0; point < points.size(); ++point) {
    const io::SweepRun r = io::DecomposeRun(spec, point * spec.seeds_per_point());
    std::vector<std::size_t> others = r.value_index;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(a));
    Line& line = lines[others];
    const PointStats& p = points[point];
    if (line.mean.label.empty()) line.mean.label = PointLabel(spec, r, a);
    const double x = xs[r.value_index[a]];
    if ((p.*what.values).empty()) continue;
    const MeanCi m = MeanWithCi(p.*what.values);
    line.mean.points.push_back({x, m.mean, m.half_width});
    if (what.bounds && !p.lower_bound.empty())
      line.lower.points.push_back({x, Mean(p.lower_bound), std::nullopt});
    if (what.bounds && !p.relay_bound.empty())
      line.relay.points.push_back({x, Mean(p.relay_bound), std::nullopt});
  }
  std::vector<plot::ErrorBarSeries> means, bounds;
  std::vector<double> ys, all_x;
  for (auto& [key, line] : lines) {
    if (line.mean.points.empty()) continue;
    for (plot::ErrorBarSeries* s : {&line.mean, &line.lower, &line.relay}) {
      std::sort(s->points.begin(), s->points.end(),
                [](const auto& p, const auto& q) { return p.x < q.x; });
      for (const plot::ErrorBarPoint& pt : s->points) ys.push_back(pt.y);
    }
    const std::string of = line.mean.label.empty() ? "" : " (" + line.mean.label + ")";
    if (line.mean.label.empty()) line.mean.label = what.what;
    const int colour = static_cast<int>(means.size());
    if (!line.lower.points.empty()) {
      line.lower.label = "T*" + of;
      line.lower.bound = true;
      line.lower.colour_of = colour;
      bounds.push_back(line.lower);
    }
    // the relay bound only where it says more than T* (a relay law, a graph with delays)
    bool relay_differs = false;
    for (std::size_t k = 0; k < line.relay.points.size() && k < line.lower.points.size(); ++k)
      relay_differs |= line.relay.points[k].y > line.lower.points[k].y * (1.0 + 1e-9);
    if (relay_differs) {
      line.relay.label = "relay bound T_d" + of;
      line.relay.bound = true;
      line.relay.colour_of = colour;
      bounds.push_back(line.relay);
    }
    for (const plot::ErrorBarPoint& pt : line.mean.points) all_x.push_back(pt.x);
    means.push_back(std::move(line.mean));
  }
  if (means.empty()) return;
  if (what.values == &PointStats::ratio) {
    // t_c / T* = 1: no law converges sooner
    const auto [lo, hi] = std::minmax_element(all_x.begin(), all_x.end());
    plot::ErrorBarSeries one{"t_c = T* (no law is faster)",
                             {{*lo, 1.0, std::nullopt}, {*hi, 1.0, std::nullopt}},
                             true,
                             -1};
    bounds.push_back(std::move(one));
    ys.push_back(1.0);
  }
  means.insert(means.end(), bounds.begin(), bounds.end());
  plot::LinePlotLabels labels{spec.name + ": " + what.what + " vs " + spec.axes[a].key +
                                  (spec.seeds_per_point() > 1 ? " (mean, 95 % CI over seeds)" : ""),
                              AxisTitle(spec.axes[a].key), what.y_label};
  labels.log_x = SpansDecades(xs);
  labels.log_y = SpansDecades(ys);
  WritePlot(means, labels, dir / "plots" / (FileStem(what.stem, spec.axes[a].key) + ".png"), quiet,
            pngs);
}

// runs of one point whose E(t)/E0 the band plot averages, at most this many
constexpr std::size_t kMaxBandRuns = 30;
// points the band plot draws, at most this many (more would be a blur)
constexpr std::size_t kMaxBandPoints = 12;

// E(t)/E0 of each point: the mean over its runs (seeds) with the 95 % interval at each sample
void ErrorBandFigure(const io::SweepSpec& spec, const std::vector<PointStats>& points,
                     const fs::path& dir, bool quiet, std::vector<fs::path>* pngs) {
  if (points.size() > kMaxBandPoints) return;
  std::vector<plot::BandSeries> series;
  for (std::uint64_t point = 0; point < points.size(); ++point) {
    const PointStats& p = points[point];
    std::vector<std::vector<double>> curves;
    std::vector<double> t;
    for (std::size_t k = 0; k < p.ok_runs.size() && k < kMaxBandRuns; ++k) {
      auto curve = plot::RelativeError(RunFolder(dir, spec, p.ok_runs[k]));
      if (!curve) return;  // a sweep that keeps summaries only, or a trace that cannot be read
      auto& [times, rel] = *curve;
      if (times.empty()) continue;
      if (t.empty()) {
        t = times;
      } else {
        // runs of one point log the same times; one that an extension ran longer is cut to the
        // others, one with other samples is left out
        const std::size_t n = std::min(t.size(), times.size());
        if (times[n - 1] != t[n - 1]) continue;
        t.resize(n);
      }
      curves.push_back(std::move(rel));
    }
    if (curves.empty() || t.empty()) continue;
    plot::BandSeries band;
    band.label =
        PointLabel(spec, io::DecomposeRun(spec, point * spec.seeds_per_point()), spec.axes.size());
    if (band.label.empty()) band.label = "E(t) / E0";
    band.label += " (" + std::to_string(curves.size()) + " runs)";
    band.t = t;
    std::vector<double> at(curves.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      for (std::size_t c = 0; c < curves.size(); ++c) at[c] = curves[c][i];
      const MeanCi m = MeanWithCi(at);
      band.mean.push_back(m.mean);
      band.lo.push_back(m.mean - m.half_width.value_or(0.0));
      band.hi.push_back(m.mean + m.half_width.value_or(0.0));
    }
    series.push_back(std::move(band));
  }
  if (series.empty()) return;
  plot::LinePlotLabels labels{spec.name + ": E(t) / E0, mean over seeds with its 95 % interval",
                              "time t (s)",
                              "relative error E(t) / E0 (E = max_i max(|wR - q_rR|, |wL - q_rL|))"};
  labels.log_y = true;
  auto written = plot::WriteBandPlot(series, labels, dir / "plots" / "relative_error.png",
                                     plot::PlotOptions{});
  if (!written) {
    if (!quiet)
      std::fprintf(stderr, "warning: no plot relative_error.png: %s\n",
                   written.error().ToString().c_str());
    return;
  }
  pngs->push_back(*written);
}

// against each numeric axis that varies: t_c with T* (and the relay bound) and t_c / T*, one line
// per combination of the other axes; and E(t)/E0 of each point with its band over seeds
std::vector<fs::path> Plots(const io::SweepSpec& spec, const std::vector<PointStats>& points,
                            const fs::path& dir, bool quiet) {
  std::vector<fs::path> pngs;
  const AxisPlot kConvergence{"convergence_time", "convergence time t_c",
                              "convergence time t_c (s)", &PointStats::t_c, true};
  const AxisPlot kRatio{"optimality_ratio", "t_c / T*", "t_c / T* (1: time-optimal)",
                        &PointStats::ratio, false};
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const io::SweepAxis& axis = spec.axes[a];
    std::vector<double> xs;
    for (const std::string& v : axis.values) {
      if (auto x = NumericValue(v)) xs.push_back(*x);
    }
    if (xs.size() != axis.values.size() || xs.size() < 2) continue;
    AxisFigure(spec, points, a, xs, kConvergence, dir, quiet, &pngs);
    AxisFigure(spec, points, a, xs, kRatio, dir, quiet, &pngs);
  }
  ErrorBandFigure(spec, points, dir, quiet, &pngs);
  return pngs;
}

}  // namespace

core::Result<GatherResult> GatherSweep(const fs::path& dir, bool plots, bool quiet) {
  auto spec = io::ReadSweepJson(io::In(dir, io::kSweepSpecFile));
  if (!spec) return spec.error();
  std::vector<RunRow> rows;
  GatherResult g;
  PointWorlds worlds(*spec, dir);
  Progress progress("[" + spec->name + "] gathering " + std::to_string(spec->run_count()) + " runs",
                    quiet);
  for (std::uint64_t run = 0; run < spec->run_count(); ++run) {
    const fs::path folder = RunFolder(dir, *spec, run);
    rows.push_back(ReadRun(folder));
    if (rows.back().status == RunRow::Status::kOk && !worlds.Matches(folder, run)) {
      // the row would carry this run's axis values and seed for a world that had others
      rows.back() = RunRow{};
      rows.back().status = RunRow::Status::kFailed;
      rows.back().message =
          "error: " + io::In(folder, io::kWorldFile).string() +
          " is not the world of this run's point (was sweep.json edited, or the folder copied "
          "from another sweep?); run the sweep again to redo it";
    }
    for (const std::string& kind : rows.back().warning_kinds) ++g.warnings[kind];
    g.cpu_s += rows.back().cpu_s.value_or(0.0);
    progress.Update(static_cast<double>(run + 1) / static_cast<double>(spec->run_count()));
    switch (rows.back().status) {
      case RunRow::Status::kOk:
        ++g.ok;
        break;
      case RunRow::Status::kFailed:
        ++g.failed;
        g.failures[rows.back().message].push_back(run);
        break;
      case RunRow::Status::kMissing:
        ++g.missing;
        break;
    }
  }
  progress.Done();
  g.drawn = DrawnKeys(dir, *spec);
  g.seeds_change_nothing =
      spec->seeds_per_point() > 1 && g.ok > 0 &&
      std::none_of(rows.begin(), rows.end(), [](const RunRow& r) { return r.noisy; }) &&
      g.drawn.empty();
  if (auto s =
          core::WriteFileAtomically(io::In(dir, io::kSweepCsvFile), SweepCsv(*spec, dir, rows));
      !s)
    return s.error();
  if (auto s = core::WriteFileAtomically(io::In(dir, io::kSweepTimingFile), TimingCsv(rows)); !s)
    return s.error();
  const std::vector<PointStats> points = Points(*spec, rows);
  if (auto s =
          core::WriteFileAtomically(io::In(dir, io::kSweepReportFile), SweepMd(*spec, points, g));
      !s)
    return s.error();
  if (plots) Plots(*spec, points, dir, quiet);
  if (!quiet && !g.warnings.empty())
    std::fprintf(stderr, "warning: %s\n", WarningCounts(g).c_str());
  if (!quiet && g.seeds_change_nothing)
    std::fprintf(stderr, "warning: %s\n", SeedsWarning(*spec).c_str());
  return g;
}

}  // namespace tocsim::app

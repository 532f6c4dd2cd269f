// results.md from the manifest's sections and the sweeps' run folders (paper_report.h).
#include "app/paper_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "app/student_t.h"
#include "app/sweep.h"
#include "io/run_folder.h"

namespace tocsim::app {
namespace {

namespace fs = std::filesystem;

PaperRun ReadRun(const io::PaperSweep& sweep, const fs::path& dir, std::uint64_t run) {
  PaperRun r;
  const io::SweepRun d = io::DecomposeRun(sweep.spec, run);
  for (std::size_t a = 0; a < sweep.spec.axes.size(); ++a)
    r.values.push_back(sweep.spec.axes[a].values[d.value_index[a]]);
  // the world's name: a world axis's value looked up, or the sweep's one world
  const std::string file =
      sweep.spec.axes.empty() || sweep.spec.axes[0].kind != io::SweepAxis::Kind::kWorld
          ? ""
          : r.values[0];
  for (const auto& [value, name] : sweep.world_names) {
    if (value == file) r.world_name = name;
  }
  r.folder = RunFolder(dir, sweep.spec, run);
  auto j = io::Summary::Read(r.folder);
  if (!j) return r;
  for (const std::string& m : io::SummaryNumberPaths()) {
    if (auto v = j->Number(m)) r.metrics[m] = *v;
  }
  r.ok = true;
  return r;
}

bool Matches(const io::PaperSweep& sweep, const PaperRun& run, const io::PaperWhere& where) {
  for (const auto& [axis, value] : where) {
    for (std::size_t a = 0; a < sweep.spec.axes.size(); ++a) {
      if (sweep.spec.axes[a].key != axis) continue;
      const bool world = sweep.spec.axes[a].kind == io::SweepAxis::Kind::kWorld;
      if (run.values[a] != value && !(world && run.world_name == value)) return false;
    }
  }
  return true;
}

// `base` with the keys of `over` replaced or added
io::PaperWhere Merge(io::PaperWhere base, const io::PaperWhere& over) {
  for (const auto& [k, v] : over) {
    auto it = std::find_if(base.begin(), base.end(), [&](const auto& p) { return p.first == k; });
    if (it != base.end()) {
      it->second = v;
    } else {
      base.emplace_back(k, v);
    }
  }
  return base;
}

// the statistic of a metric over some runs (`count`, `converged` need no metric)
std::optional<double> Stat(const std::vector<const PaperRun*>& runs, const io::PaperCell& c) {
  if (c.stat == "count") return static_cast<double>(runs.size());
  if (c.stat == "converged") {
    return static_cast<double>(std::count_if(runs.begin(), runs.end(), [](const PaperRun* r) {
      return r->metrics.count("convergence_time") > 0;
    }));
  }
  std::vector<double> xs;
  for (const PaperRun* r : runs) {
    auto v = r->metrics.find(c.metric);
    if (v == r->metrics.end()) continue;
    double x = v->second;
    if (!c.per.empty()) {
      auto d = r->metrics.find(c.per);
      if (d == r->metrics.end() || d->second == 0.0) continue;
      x /= d->second;
    }
    xs.push_back(x);
  }
  if (c.stat == "value") {
    if (runs.size() != 1 || xs.size() != 1) return std::nullopt;
    return xs[0];
  }
  if (xs.empty()) return std::nullopt;
  if (c.stat == "min") return *std::min_element(xs.begin(), xs.end());
  if (c.stat == "max") return *std::max_element(xs.begin(), xs.end());
  double sum = 0.0;
  for (double x : xs) sum += x;
  if (c.stat == "sum") return sum;
  const MeanCi m = MeanWithCi(xs);
  if (c.stat == "mean") return m.mean;
  return m.half_width;  // ci
}

std::string Format(const std::string& format, double v) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format.c_str(), v);
  return buf;
}

// "< 2" on a value
bool Holds(const std::string& check, double v) {
  std::size_t k = 0;
  while (k < check.size() && (check[k] == '<' || check[k] == '>' || check[k] == '=')) ++k;
  const std::string op = check.substr(0, k);
  const double x = std::strtod(check.c_str() + k, nullptr);
  if (op == "<") return v < x;
  if (op == "<=") return v <= x;
  if (op == ">") return v > x;
  return v >= x;
}

// the text of a cell: the formatted number, `k / n` for converged, or the cell's `none`
std::string CellText(const io::PaperManifest& m, const PaperData& data, const std::string& sweep,
                     const io::PaperWhere& base, const io::PaperCell& c) {
  const auto v = CellValue(m, data, sweep, base, c);
  if (!v) return c.none;
  if (c.stat == "converged") {
    const std::size_t n = SelectRuns(m, data, sweep, Merge(base, c.where)).size();
    return Format("%.0f", *v) + " / " + std::to_string(n);
  }
  return Format(c.format, *v);
}

// the distinct values of a metric over the facts sweep's runs, or an extend setting
std::string Fact(const io::PaperManifest& m, const PaperData& data, const std::string& name) {
  const io::PaperSweep* s = m.sweep(m.facts);
  if (name == "extend.factor") return Format("%g", s->spec.extend.factor);
  if (name == "extend.max_duration") return Format("%g", s->spec.extend.max_duration_s);
  std::set<double> seen;
  std::string out;
  for (const PaperRun& r : data.runs.at(m.facts)) {
    auto v = r.metrics.find(name);
    if (v == r.metrics.end() || !seen.insert(v->second).second) continue;
    out += (out.empty() ? "" : ", ") + Format("%g", v->second);
  }
  return out.empty() ? "n/a" : out;
}

// `{tau_max}` -> the facts sweep's values (the manifest reader checked the names)
std::string FillFacts(const io::PaperManifest& m, const PaperData& data, const std::string& text) {
  static const std::regex kPlaceholder(R"(\{([a-z_.]+)\})");
  std::string out;
  auto last = text.cbegin();
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kPlaceholder);
       it != std::sregex_iterator(); ++it) {
    out.append(last, (*it)[0].first);
    out += Fact(m, data, (*it)[1]);
    last = (*it)[0].second;
  }
  out.append(last, text.cend());
  return out;
}

// the label of a row axis value: a world's name for the world axis
std::string RowLabel(const io::PaperSweep& s, const PaperRun& r, const std::string& axis) {
  for (std::size_t a = 0; a < s.spec.axes.size(); ++a) {
    if (s.spec.axes[a].key != axis) continue;
    return s.spec.axes[a].kind == io::SweepAxis::Kind::kWorld ? r.world_name : r.values[a];
  }
  return "";
}

std::string RenderTable(const io::PaperManifest& m, const PaperData& data,
                        const io::PaperTable& t) {
  const io::PaperSweep& s = *m.sweep(t.sweep);
  std::ostringstream md;
  md << "|";
  for (const std::string& r : t.rows) md << " " << r << " |";
  for (const auto& [head, cell] : t.columns) md << " " << head << " |";
  md << "\n|";
  for (std::size_t k = 0; k < t.rows.size(); ++k) md << "---|";
  for (std::size_t k = 0; k < t.columns.size(); ++k) md << "---:|";
  md << "\n";
  std::vector<std::vector<std::string>> done;
  for (const PaperRun* r : SelectRuns(m, data, t.sweep, t.where)) {
    std::vector<std::string> key;
    io::PaperWhere where = t.where;
    for (const std::string& axis : t.rows) {
      key.push_back(RowLabel(s, *r, axis));
      where = Merge(where, {{axis, key.back()}});
    }
    if (std::find(done.begin(), done.end(), key) != done.end()) continue;
    done.push_back(key);
    md << "|";
    for (const std::string& k : key) md << " " << k << " |";
    for (const auto& [head, cell] : t.columns)
      md << " " << CellText(m, data, t.sweep, where, cell) << " |";
    md << "\n";
  }
  return md.str();
}

std::string RenderClaim(const io::PaperManifest& m, const PaperData& data,
                        const io::PaperClaim& c) {
  std::ostringstream md;
  md << "**" << c.figure << ": " << c.claim << "** The paper: " << c.paper << ".\n\n";
  const bool checks = std::any_of(c.measures.begin(), c.measures.end(),
                                  [](const auto& x) { return !x.cell.check.empty(); });
  md << "| | the paper | we measure |" << (checks ? " the claim |" : "") << "\n|---|---:|---:|"
     << (checks ? "---|" : "") << "\n";
  for (const auto& x : c.measures) {
    md << "| " << x.what << " | " << (x.paper.empty() ? "-" : x.paper) << " | "
       << CellText(m, data, c.sweep, {}, x.cell) << " |";
    if (checks) {
      const auto v = CellValue(m, data, c.sweep, {}, x.cell);
      md << " "
         << (x.cell.check.empty()      ? ""
             : !v                      ? "n/a"
             : Holds(x.cell.check, *v) ? "holds"
                                       : "does not hold")
         << " |";
    }
    md << "\n";
  }
  if (!c.note.empty()) md << "\n" << FillFacts(m, data, c.note);
  return md.str();
}

std::string RenderPlots(const PaperPictures& p) {
  if (p.skipped) return "(no plots: made with --no-plots)\n";
  std::ostringstream md;
  for (const std::string& l : p.links) md << "- [" << l << "](" << l << ")\n";
  for (const std::string& e : p.embeds)
    md << "\n![" << fs::path(e).stem().string() << "](" << e << ")\n";
  return md.str();
}

}  // namespace

PaperData LoadPaperData(const io::PaperManifest& manifest, const fs::path& runs_root) {
  PaperData data;
  for (const io::PaperSweep& s : manifest.sweeps) {
    const fs::path dir = runs_root / s.spec.name;
    data.dirs[s.spec.name] = dir;
    auto& runs = data.runs[s.spec.name];
    for (std::uint64_t run = 0; run < s.spec.run_count(); ++run)
      runs.push_back(ReadRun(s, dir, run));
  }
  return data;
}

std::vector<const PaperRun*> SelectRuns(const io::PaperManifest& manifest, const PaperData& data,
                                        const std::string& sweep, const io::PaperWhere& where) {
  std::vector<const PaperRun*> out;
  const io::PaperSweep* s = manifest.sweep(sweep);
  for (const PaperRun& r : data.runs.at(sweep)) {
    if (Matches(*s, r, where)) out.push_back(&r);
  }
  return out;
}

std::optional<double> CellValue(const io::PaperManifest& manifest, const PaperData& data,
                                const std::string& sweep, const io::PaperWhere& base,
                                const io::PaperCell& cell) {
  auto v = Stat(SelectRuns(manifest, data, sweep, Merge(base, cell.where)), cell);
  if (v && cell.over) {
    const auto d = Stat(SelectRuns(manifest, data, sweep, Merge(base, *cell.over)), cell);
    if (!d || *d == 0.0) return std::nullopt;
    *v /= *d;
  }
  if (v) *v *= cell.scale;
  return v;
}

std::string RenderResults(const io::PaperManifest& manifest, const PaperData& data,
                          const PaperPictures& pictures) {
  std::ostringstream md;
  md << "# " << manifest.title << "\n";
  for (const io::PaperSection& sec : manifest.sections) {
    std::string part;
    switch (sec.kind) {
      case io::PaperSection::Kind::kText:
        part = FillFacts(manifest, data, sec.text);
        break;
      case io::PaperSection::Kind::kTable:
        part = RenderTable(manifest, data, sec.table);
        break;
      case io::PaperSection::Kind::kClaim:
        part = RenderClaim(manifest, data, sec.claim);
        break;
      case io::PaperSection::Kind::kPlots:
        part = RenderPlots(pictures);
        break;
    }
    // sections apart by one blank line, whether or not their text ends in a newline
    md << "\n" << part << (part.empty() || part.back() != '\n' ? "\n" : "");
  }
  return md.str();
}

}  // namespace tocsim::app

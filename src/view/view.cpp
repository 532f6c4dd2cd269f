#include "view/view.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "io/run_folder.h"
#include "model/engine_kind.h"
#include "view/bundle.h"
#include "view/page_data.h"
#include "view/run_reader.h"
#include "view/sweep_data.h"

namespace tocsim::view {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kBytesPerMb = 1e6;

// JSON inside <script>: "</" would end the block, so it becomes "<\/" (the same string to JSON)
std::string ScriptSafe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Html(const std::string& title, const json& data) {
  std::string html =
      "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"generator\" content=\"tocsim view\">\n<title>";
  html += HtmlEscape(title);
  html += "</title>\n</head>\n<body>\n<div id=\"tocsim-root\">loading...</div>\n";
  html += "<script type=\"application/json\" id=\"tocsim-data\">";
  html += ScriptSafe(data.dump());
  html += "</script>\n<script>\n";
  html += Bundle();
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

// the budget check: the page's size before it is built, and the --fps that would fit
core::Status CheckBudget(const fs::path& dir, std::size_t bytes, const Sampling& sampling,
                         const PageOptions& options) {
  const double budget = options.max_mb * kBytesPerMb;
  if (static_cast<double>(bytes) <= budget) return core::Ok{};
  const double fixed = static_cast<double>(Bundle().size()) + 65536.0;
  char msg[400];
  if (budget <= fixed || !(sampling.sample_dt_s > 0)) {
    std::snprintf(msg, sizeof(msg),
                  "the page would be %.1f MB (the viewer alone takes %.1f MB), over the budget of "
                  "--max-mb %g: raise --max-mb",
                  static_cast<double>(bytes) / kBytesPerMb, fixed / kBytesPerMb, options.max_mb);
    return core::BadInput(dir.string(), 0, "", msg);
  }
  // the data shrinks with the stride: the smallest stride that fits, as a rate (rounded down, so
  // that ChooseSampling gives that stride back)
  const double fps_now = 1.0 / sampling.sample_dt_s;
  const double log_dt = sampling.sample_dt_s / static_cast<double>(sampling.stride);
  const double stride_fit = std::ceil(static_cast<double>(sampling.stride) *
                                      (static_cast<double>(bytes) - fixed) / (budget - fixed));
  const double fit_raw = 1.0 / (stride_fit * log_dt);
  const double scale = std::pow(10.0, std::floor(std::log10(fit_raw)) - 3.0);
  const double fit = std::floor(fit_raw / scale) * scale;
  std::snprintf(msg, sizeof(msg),
                "the page would be %.1f MB at %.4g samples per simulated second, over the budget "
                "of --max-mb %g; pass --fps %.4g or less, or a larger --max-mb",
                static_cast<double>(bytes) / kBytesPerMb, fps_now, options.max_mb, fit);
  return core::BadInput(dir.string(), 0, "", msg);
}

struct Built {
  std::string html;
  std::size_t samples = 0;
  double sample_dt_s = 0;
};

// a run page, or a compare page (the variants' runs, the rigid body solid, the others ghosts)
core::Result<Built> RunsPage(const fs::path& dir, const std::vector<fs::path>& run_dirs,
                             const std::vector<std::string>& labels, const PageOptions& options) {
  std::vector<RunFolderData> runs;
  for (const fs::path& d : run_dirs) {
    auto run = ReadRunFolder(d);
    if (!run) return run.error();
    runs.push_back(std::move(*run));
  }
  RunFolderData& primary = runs.back();
  const Sampling sampling = ChooseSampling(primary, options.fps);
  std::size_t bytes = Bundle().size() + 65536;
  std::vector<Sampling> each;
  for (const RunFolderData& r : runs) {
    // every run on the primary's time step, so a compare page's layers share their samples
    Sampling s = ChooseSampling(r, options.fps);
    if (&r != &primary && sampling.sample_dt_s > 0 && s.sample_dt_s > 0) {
      const double log_dt = s.sample_dt_s / static_cast<double>(s.stride);
      s.stride = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::llround(sampling.sample_dt_s / log_dt)));
      s.samples = (r.ticks + s.stride - 1) / s.stride + ((r.ticks - 1) % s.stride ? 1 : 0);
      s.sample_dt_s = log_dt * static_cast<double>(s.stride);
    }
    each.push_back(s);
    bytes += EstimateRunBytes(r, s);
  }
  if (auto s = CheckBudget(dir, bytes, sampling, options); !s) return s.error();
  json data;
  data["format"] = "tocsim-view 1";
  data["kind"] = runs.size() > 1 ? "compare" : "run";
  data["primary"] = runs.size() - 1;
  data["runs"] = json::array();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    data["runs"].push_back(RunJson(runs[r], each[r], labels[r]));
  }
  const std::string world = primary.summary.at("world").get<std::string>();
  data["title"] = world;
  Built b;
  b.html = Html("tocsim view: " + world + (runs.size() > 1 ? " (compare)" : ""), data);
  b.samples = sampling.samples;
  b.sample_dt_s = sampling.sample_dt_s;
  return b;
}

// the folder's own name, also when given with a trailing slash
std::string FolderName(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

core::Result<Built> Build(const fs::path& dir, const fs::path& out, const PageOptions& options) {
  auto kind = DetectFolder(dir);
  if (!kind) return kind.error();
  if (*kind == FolderKind::kRun) return RunsPage(dir, {dir}, {FolderName(dir)}, options);
  if (*kind == FolderKind::kCompare) {
    std::vector<fs::path> dirs;
    std::vector<std::string> labels;
    for (const model::EngineVariant& v : model::kCompareVariants) {
      dirs.push_back(dir / std::string(v.name));
      labels.emplace_back(v.name);
    }
    return RunsPage(dir, dirs, labels, options);
  }
  auto sweep = SweepJson(dir, out);
  if (!sweep) return sweep.error();
  Built b;
  b.html = Html("tocsim view: sweep " + sweep->at("sweep").at("name").get<std::string>(), *sweep);
  return b;
}

}  // namespace

bool HasBundle() { return !Bundle().empty(); }

core::Result<FolderKind> DetectFolder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return core::BadInput(dir.string(), 0, "", "no such folder");
  if (fs::exists(io::In(dir, io::kCompareJsonFile), ec)) return FolderKind::kCompare;
  if (fs::exists(io::In(dir, io::kSweepCsvFile), ec)) return FolderKind::kSweep;
  const bool summary = fs::exists(io::In(dir, io::kSummaryFile), ec);
  const bool trace = io::HasTrace(dir);
  if (summary && trace) return FolderKind::kRun;
  if (summary || trace) {
    return core::BadInput(io::In(dir, summary ? io::kTraceFile : io::kSummaryFile).string(), 0, "",
                          "missing: a run folder has both summary.json and trace.csv");
  }
  return core::BadInput(dir.string(), 0, "",
                        "not a run folder (summary.json, trace.csv), a compare folder "
                        "(compare.json) or a sweep folder (sweep.csv)");
}

core::Result<PageReport> WritePage(const fs::path& dir, const fs::path& out,
                                   const PageOptions& options) {
  if (!HasBundle()) {
    return core::Internal(
        "this tocsim was built without the viewer's JavaScript (node and npm were missing when "
        "it was configured): run scripts/install-deps.sh, then configure and build again");
  }
  if (!(options.max_mb > 0) || (options.fps && !(*options.fps > 0))) {
    return core::BadInput("", 0, options.fps ? "--fps" : "--max-mb", "must be positive");
  }
  auto built = Build(dir, out, options);
  if (!built) return built.error();
  if (auto s = core::WriteFileAtomically(out, built->html); !s) return s.error();
  PageReport r;
  r.path = out;
  r.bytes = built->html.size();
  r.samples = built->samples;
  r.sample_dt_s = built->sample_dt_s;
  return r;
}

}  // namespace tocsim::view

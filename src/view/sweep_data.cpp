#include "view/sweep_data.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "io/run_folder.h"
#include "view/page_data.h"

namespace tocsim::view {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

core::Result<std::string> ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::BadInput(path.string(), 0, "", "cannot open the file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// one line of sweep.csv: fields split at commas, "quoted" fields with "" for a quote
core::Result<std::vector<std::string>> CsvFields(const std::string& line, const std::string& file,
                                                 int line_no) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) return core::BadInput(file, line_no, "", "a quoted field is not closed");
  return fields;
}

// sweep.md: the text before the table, and the table of points (the separator row dropped)
core::Status ReadSweepMd(const fs::path& path, json* sweep) {
  auto text = ReadText(path);
  if (!text) return text.error();
  std::string intro;
  json head = json::array(), rows = json::array();
  int line_no = 0;
  for (const std::string& line : Lines(*text)) {
    ++line_no;
    if (line.rfind("# ", 0) == 0) continue;
    if (line.empty() || line[0] != '|') {
      if (head.empty() && !line.empty()) intro += (intro.empty() ? "" : " ") + line;
      continue;
    }
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|') {
        cells.push_back(Trim(cell));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    if (head.empty()) {
      head = cells;
    } else if (cells.empty() || cells[0].rfind("---", 0) != 0) {
      if (cells.size() != head.size()) {
        return core::BadInput(path.string(), line_no, "",
                              "the table row has " + std::to_string(cells.size()) +
                                  " cells, its header " + std::to_string(head.size()));
      }
      rows.push_back(cells);
    }
  }
  (*sweep)["intro"] = intro;
  if (!head.empty()) (*sweep)["points"] = {{"head", head}, {"rows", rows}};
  return core::Ok{};
}

// the run folders under runs/, by run number
std::map<long long, fs::path> RunFolders(const fs::path& dir) {
  std::map<long long, fs::path> folders;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(io::In(dir, io::kSweepRunsDir), ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory(ec) || name.empty() ||
        name.find_first_not_of("0123456789") != std::string::npos || name.size() > 18) {
      continue;
    }
    folders[std::stoll(name)] = e.path();
  }
  return folders;
}

// sweep.csv: its rows, and for each run the link to its page beside the run
core::Status ReadSweepCsv(const fs::path& dir, const fs::path& out, json* sweep) {
  const fs::path path = io::In(dir, io::kSweepCsvFile);
  auto text = ReadText(path);
  if (!text) return text.error();
  const std::vector<std::string> lines = Lines(*text);
  if (lines.empty() || lines[0].empty()) {
    return core::BadInput(path.string(), 1, "", "the file is empty (no header row)");
  }
  auto head = CsvFields(lines[0], path.string(), 1);
  if (!head) return head.error();
  if (head->empty() || (*head)[0] != "run") {
    return core::BadInput(path.string(), 1, "", "the first column must be run (a sweep.csv)");
  }
  const std::map<long long, fs::path> folders = RunFolders(dir);
  const fs::path out_dir = fs::absolute(out).parent_path();
  json rows = json::array(), pages = json::array();
  for (std::size_t l = 1; l < lines.size(); ++l) {
    if (lines[l].empty()) continue;
    const int line_no = static_cast<int>(l + 1);
    auto f = CsvFields(lines[l], path.string(), line_no);
    if (!f) return f.error();
    if (f->size() != head->size()) {
      return core::BadInput(path.string(), line_no, "",
                            "row has " + std::to_string(f->size()) + " fields, the header has " +
                                std::to_string(head->size()));
    }
    const std::string& run = (*f)[0];
    if (run.empty() || run.find_first_not_of("0123456789") != std::string::npos ||
        run.size() > 18) {
      return core::BadInput(path.string(), line_no, "column run", "'" + run + "' is not a run");
    }
    const auto it = folders.find(std::stoll(run));
    json page = {{"written", false}, {"href", ""}, {"folder", ""}};
    if (it != folders.end()) {
      const fs::path html = it->second / "view.html";
      std::error_code ec;
      page["written"] = fs::exists(html, ec);
      page["href"] = fs::absolute(html).lexically_relative(out_dir).generic_string();
      page["folder"] = it->second.generic_string();
    }
    rows.push_back(*f);
    pages.push_back(std::move(page));
  }
  (*sweep)["runs"] = {{"head", *head}, {"rows", rows}, {"pages", pages}};
  return core::Ok{};
}

// the t_c plots of `tocsim sweep`, embedded as PNG
core::Result<json> Plots(const fs::path& dir) {
  json plots = json::array();
  std::vector<fs::path> pngs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "plots", ec)) {
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  }
  std::sort(pngs.begin(), pngs.end());
  for (const fs::path& p : pngs) {
    auto bytes = ReadText(p);
    if (!bytes) return bytes.error();
    plots.push_back({{"name", p.filename().string()}, {"png", Base64(*bytes)}});
  }
  return plots;
}

}  // namespace

core::Result<json> SweepJson(const fs::path& dir, const fs::path& out) {
  json sweep;
  sweep["dir"] = dir.generic_string();
  fs::path name = fs::absolute(dir).lexically_normal();
  if (name.filename().empty()) name = name.parent_path();
  sweep["name"] = name.filename().string();
  std::error_code ec;
  if (fs::exists(io::In(dir, io::kSweepReportFile), ec)) {
    if (auto s = ReadSweepMd(io::In(dir, io::kSweepReportFile), &sweep); !s) return s.error();
    if (auto text = ReadText(io::In(dir, io::kSweepReportFile));
        text && text->rfind("# Sweep ", 0) == 0) {
      sweep["name"] = Trim(Lines(*text)[0].substr(8));
    }
  }
  if (auto s = ReadSweepCsv(dir, out, &sweep); !s) return s.error();
  auto plots = Plots(dir);
  if (!plots) return plots.error();
  sweep["plots"] = std::move(*plots);
  return json{{"format", "tocsim-view 1"},
              {"kind", "sweep"},
              {"title", sweep["name"]},
              {"sweep", std::move(sweep)}};
}

}  // namespace tocsim::view

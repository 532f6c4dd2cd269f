// `tocsim schema`: the world file's keys from the schema table (io/world_schema.h), or with
// `--summary` the fields of a run folder's summary.json (io/run_folder.h).
#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "io/run_folder.h"
#include "io/world_schema.h"

namespace tocsim::app {
namespace {

struct SchemaArgs {
  bool markdown = false;
  bool summary = false;
};

// the summary's field table as plain text: one field per line
std::string SummaryFieldsText() {
  std::string out;
  for (const io::SummaryField& f : io::SummaryFields()) {
    out += std::string(f.path) + "  " + std::string(f.type);
    if (!f.unit.empty()) out += ", " + std::string(f.unit);
    out += "  [" + std::string(f.engines) + "]  " + std::string(f.meaning) + "\n";
  }
  return out;
}

}  // namespace

void RegisterSchema(CLI::App& app, Action* action) {
  auto args = std::make_shared<SchemaArgs>();
  CLI::App* cmd = app.add_subcommand(
      "schema",
      "Print the world file's keys (path, type, range, required or default, meaning), or with "
      "--summary the fields of a run folder's summary.json (type, unit, who writes it, meaning).");
  cmd->add_flag("--markdown", args->markdown, "As a Markdown table (the tables of README.md)");
  cmd->add_flag("--summary", args->summary, "The fields of summary.json instead of the world keys");
  cmd->callback([args, action] {
    *action = [args]() -> int {
      std::string text;
      if (args->summary) {
        text = args->markdown ? io::SummaryFieldsMarkdown() : SummaryFieldsText();
      } else {
        text = args->markdown ? io::WorldKeysMarkdown() : io::WorldKeysText();
      }
      std::fputs(text.c_str(), stdout);
      return std::fflush(stdout) == 0 ? 0 : 1;
    };
  });
}

}  // namespace tocsim::app

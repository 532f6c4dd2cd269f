// `tocsim schema`: the world file's keys from the schema table (io/world_schema.h).
#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "io/world_schema.h"

namespace tocsim::app {

void RegisterSchema(CLI::App& app, Action* action) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "schema", "Print the world file's keys: path, type, range, required or default, meaning.");
  cmd->add_flag("--markdown", *markdown,
                "As the Markdown table of README.md's world format section");
  cmd->callback([markdown, action] {
    *action = [markdown]() -> int {
      const std::string text = *markdown ? io::WorldKeysMarkdown() : io::WorldKeysText();
      std::fputs(text.c_str(), stdout);
      return std::fflush(stdout) == 0 ? 0 : 1;
    };
  });
}

}  // namespace tocsim::app

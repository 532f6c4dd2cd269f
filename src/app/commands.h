#pragma once
/// \file The subcommands of `tocsim`; each file registers one with the CLI11 app.

#include <CLI/CLI.hpp>
#include <functional>

namespace tocsim::app {

/// A registered subcommand sets `action` to the function that runs it and returns the exit code.
using Action = std::function<int()>;

void RegisterRun(CLI::App& app, Action* action);
void RegisterCompare(CLI::App& app, Action* action);
void RegisterPaper(CLI::App& app, Action* action);
void RegisterPlot(CLI::App& app, Action* action);
void RegisterRender(CLI::App& app, Action* action);

}  // namespace tocsim::app

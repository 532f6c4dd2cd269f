#pragma once
/// \file The subcommands of `tocsim`; each file registers one with the CLI11 app.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace tocsim::app {

/// A registered subcommand sets `action` to the function that runs it and returns the exit code.
using Action = std::function<int()>;

/// A CLI11 check that a flag's value is a positive finite number, with a short message.
inline CLI::Validator Positive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return "'" + text + "' is not a number";
        if (!(v > 0.0) || !std::isfinite(v)) return "must be a positive number, got " + text;
        return "";
      },
      "POSITIVE");
}

/// A CLI11 check that a flag's value is a non-negative integer (no wrap-around of -1) of at most
/// 2^63 - 1, the range of the world keys it overrides (noise.seed).
inline CLI::Validator NonNegativeInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "must be a non-negative integer, got '" + text + "'";
        }
        const std::string digits = text.substr(std::min(text.find_first_not_of('0'), text.size()));
        const std::string max = "9223372036854775807";
        if (digits.size() > max.size() || (digits.size() == max.size() && digits > max)) {
          return "must be at most " + max + ", got '" + text + "'";
        }
        return "";
      },
      "UINT");
}

/// `--msaa N` for the commands that render: multisample anti-aliasing samples per pixel, 0 (off)
/// or a power of two up to 16 (clamped to what OSMesa offers; llvmpipe has 4).
inline void AddMsaaOption(CLI::App* cmd, int* samples) {
  cmd->add_option("--msaa", *samples,
                  "Anti-aliasing samples per pixel: 0 (off, about 2x faster on llvmpipe), 2, 4 "
                  "(default), 8 or 16; llvmpipe (OSMesa) draws every count above 0 as 4")
      ->check(CLI::IsMember({0, 2, 4, 8, 16}));
}

void RegisterRun(CLI::App& app, Action* action);
void RegisterCompare(CLI::App& app, Action* action);
void RegisterPaper(CLI::App& app, Action* action);
void RegisterPlot(CLI::App& app, Action* action);
void RegisterRender(CLI::App& app, Action* action);
void RegisterSweep(CLI::App& app, Action* action);
void RegisterSchema(CLI::App& app, Action* action);
void RegisterView(CLI::App& app, Action* action);

/// `tocsim run --view`: writes RUN_DIR/view.html (view_command.cpp); the exit code.
int WriteViewPage(const std::filesystem::path& run_dir, bool quiet);

}  // namespace tocsim::app

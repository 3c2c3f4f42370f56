// The csgrt command's subcommands. Each one registers its options on the app and returns the
// function main() runs when that subcommand was given; the function returns the exit status
// (0 success, 1 "ran but found a problem" where a command defines it, 2 bad input or usage).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <utility>

namespace csgrt::cli {

using Runner = std::function<int()>;
struct Command {
  CLI::App* app;
  Runner run;
};

Command AddRenderCommand(CLI::App& app);  // render/cli/cmd_render.cpp
Command AddSpansCommand(CLI::App& app);   // render/cli/cmd_spans.cpp
Command AddCheckCommand(CLI::App& app);  // render/cli/cmd_check.cpp (built with the CGAL reference)
Command AddStabilityCommand(CLI::App& app);  // render/cli/cmd_stability.cpp

}  // namespace csgrt::cli

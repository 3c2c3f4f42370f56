// Placeholder until the spans subcommand lands.
#include <cstdio>

#include "render/cli.h"

namespace csgrt::cli {

Command AddSpansCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("spans", "not built yet");
  return {sub, [] {
            std::fprintf(stderr, "csgrt: spans is not built yet\n");
            return 2;
          }};
}

}  // namespace csgrt::cli

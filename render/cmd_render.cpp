// Placeholder until the render subcommand lands.
#include <cstdio>

#include "render/cli.h"

namespace csgrt::cli {

Command AddRenderCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("render", "not built yet");
  return {sub, [] {
            std::fprintf(stderr, "csgrt: render is not built yet\n");
            return 2;
          }};
}

}  // namespace csgrt::cli

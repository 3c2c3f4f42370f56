// csgrt: render CSG scenes, print their spans, check them against CGAL.
#include <cstdio>
#include <exception>
#include <vector>

#include "csg/input_error.h"
#include "render/cli.h"

#ifndef CSGRT_VERSION
#define CSGRT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace csgrt;
  CLI::App app{"csgrt " CSGRT_VERSION
               " - an exact CSG ray tracer: renders solids built by union, intersection and "
               "difference from their ray spans"};
  app.set_version_flag("--version", "csgrt " CSGRT_VERSION);
  app.require_subcommand(1);
  std::vector<cli::Command> commands;
  commands.push_back(cli::AddRenderCommand(app));
  commands.push_back(cli::AddSpansCommand(app));
#ifdef CSGRT_HAVE_REFERENCE
  commands.push_back(cli::AddCheckCommand(app));
#endif
#ifdef CSGRT_HAVE_STABILITY
  commands.push_back(cli::AddStabilityCommand(app));
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a usage error exits 2, like every other bad input.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const cli::Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "csgrt: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "csgrt: error: %s\n", e.what());
    return 2;
  }
  return 2;
}

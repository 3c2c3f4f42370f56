// csgrt: render CSG scenes, print their spans, check them against CGAL.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "render/cli/cli.h"
#include "render/cli/mit6837_args.h"

namespace {

int RunCommand(int argc, char** argv) {
  using namespace csgrt;
  CLI::App app{"csgrt " CSGRT_VERSION
               " - an exact CSG ray tracer: renders solids built by union, intersection and "
               "difference from their ray spans"};
  app.set_version_flag("--version", "csgrt " CSGRT_VERSION);
  app.require_subcommand(1);
  std::vector<cli::Command> commands;
  commands.push_back(cli::AddRenderCommand(app));
  commands.push_back(cli::AddSpansCommand(app));
#ifdef CSGRT_HAVE_REFERENCE  // `check` needs the CGAL reference, which a build may leave out
  commands.push_back(cli::AddCheckCommand(app));
#endif
  commands.push_back(cli::AddStabilityCommand(app));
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

}  // namespace

int main(int argc, char** argv) {
  // The MIT 6.837 course's flags (-input F -size W H -output F ...) stand for one or more
  // `csgrt render` runs (render/cli/mit6837_args.h).
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!csgrt::IsMitCommandLine(args)) return RunCommand(argc, argv);
  std::vector<std::vector<std::string>> runs;
  std::vector<std::string> warnings;
  try {
    runs = csgrt::TranslateMitCommandLine(args, &warnings);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "csgrt: %s\n", e.what());
    return 2;
  }
  // Once per command line, not once per image it stands for.
  for (const std::string& w : warnings)
    std::fprintf(stderr, "csgrt: <command line>: warning: %s\n", w.c_str());
  const bool werror = std::find(runs[0].begin(), runs[0].end(), "--werror") != runs[0].end();
  if (werror && !warnings.empty()) {
    std::fprintf(stderr,
                 "csgrt: <command line>: %zu warning%s, and -werror makes warnings errors\n",
                 warnings.size(), warnings.size() == 1 ? "" : "s");
    return 2;
  }
  for (std::vector<std::string>& run : runs) {
    std::vector<char*> v{argv[0]};
    for (std::string& a : run) v.push_back(a.data());
    v.push_back(nullptr);
    if (const int rc = RunCommand(static_cast<int>(v.size() - 1), v.data())) return rc;
  }
  return 0;
}

// csgrt spans SCENE [--tmin T] [--tmax T]: rays on stdin, the scene's spans along them on stdout
// (the protocol in render/readers/spans_protocol.h), so the spans are scriptable and checkable.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "render/cli/cli.h"
#include "render/cli/scene_options.h"
#include "render/readers/scene_load.h"
#include "render/readers/spans_protocol.h"

namespace csgrt::cli {

Command AddSpansCommand(CLI::App& app) {
  struct Args {
    std::string scene;
    double tmin = 0;
    double tmax = std::numeric_limits<double>::infinity();
    SceneOptions sceneOptions;  // --format, --facets, --limit, --werror
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "spans",
      "Read rays from stdin, one \"ox oy oz dx dy dz\" per line; print each ray's spans through "
      "the scene's solid as \"N t_in1 t_out1 ... t_inN t_outN\" (17 digits, inf/-inf). Blank "
      "lines and lines starting with # are skipped. Surfaces (triangles) have no spans.");
  sub->add_option("scene", args->scene, "scene file")->required();
  sub->add_option("--tmin", args->tmin,
                  "start of the t-window (default 0; write --tmin=-inf for the whole line)");
  sub->add_option("--tmax", args->tmax, "end of the t-window (default inf)");
  AddSceneOptions(sub, &args->sceneOptions);
  return {sub, [args] {
            if (std::isnan(args->tmin) || std::isnan(args->tmax) || !(args->tmin <= args->tmax))
              throw InputError("<command line>", 0, 0,
                               "--tmin must not exceed --tmax (got " + std::to_string(args->tmin) +
                                   ", " + std::to_string(args->tmax) + ")");
            const Scene scene = LoadScene(args->scene, ToLoadOptions(args->sceneOptions));
            CheckSceneWarnings(args->sceneOptions, scene, stderr);
            const CsgTree tree = CompileSceneTree(scene);
            SpansProtocol protocol(tree, TRange{args->tmin, args->tmax}, "<stdin>");
            protocol.Run(STDIN_FILENO, STDOUT_FILENO);
            return 0;
          }};
}

}  // namespace csgrt::cli

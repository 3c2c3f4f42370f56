// csgrt check SCENE [--rays N] [--seed S] [--levels L1,L2,...] [--csv FILE] [--format F]
// [--facets exact|openscad] [--limit NAME=VALUE]: csgrt's spans
// against CGAL Nef booleans over the same polyhedral leaves, and the error of each answer
// against its run time (csg/reference/check.h says what every column means).
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/base/output_file.h"
#include "csg/reference/check.h"
#include "render/cli/cli.h"
#include "render/cli/scene_options.h"
#include "render/readers/scene_load.h"

namespace csgrt::cli {

namespace {

// FILE.csv -> FILE + suffix (FILE.png, FILE.rays).
std::string Sibling(const std::string& csv, const std::string& suffix) {
  const size_t slash = csv.find_last_of('/');
  const size_t dot = csv.find_last_of('.');
  const std::string stem = (dot != std::string::npos && (slash == std::string::npos || dot > slash))
                               ? csv.substr(0, dot)
                               : csv;
  return stem + suffix;
}

}  // namespace

Command AddCheckCommand(CLI::App& app) {
  struct Args {
    std::string scene;
    std::string csv = "check.csv";
    SceneOptions sceneOptions;  // --format, --facets, --limit, --werror
    reference::CheckOptions check;
    bool noPlot = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "Check csgrt against CGAL Nef booleans: csgrt over the same polyhedral leaves must agree "
      "with Nef on every ray (exit 1 if not; the rays go to CSV-stem.rays, replayable with "
      "`csgrt spans`); analytic csgrt against Nef per tessellation level gives error against run "
      "time (table, CSV, and a log-log PNG next to the CSV).");
  sub->add_option("scene", args->scene, "scene file")->required();
  sub->add_option("--rays", args->check.rays, "number of rays (default 1000)")
      ->check(CLI::Range(size_t{1}, size_t{100000000}));
  sub->add_option("--seed", args->check.seed, "seed of the random rays (default 1)");
  CLI::Option* levels =
      sub->add_option("--levels", args->check.levels,
                      "tessellation levels, comma separated (default 0,1,2,3, without the levels "
                      "of more than 100000 leaf triangles)")
          ->delimiter(',')
          ->check(CLI::Range(0, kMaxTessellationLevel));
  sub->add_option("--csv", args->csv, "CSV output (default check.csv); the PNG goes beside it");
  AddSceneOptions(sub, &args->sceneOptions);
  sub->add_flag("--no-plot", args->noPlot, "do not draw the PNG");
  sub->add_flag("!--no-bracket", args->check.bracket,
                "skip the inner/outer bracket check of the analytic spans");
  return {sub, [args, levels] {
            args->check.levelsGiven = levels->count() > 0;
            const Scene scene = LoadScene(args->scene, ToLoadOptions(args->sceneOptions));
            CheckSceneWarnings(args->sceneOptions, scene, stderr);
            if (!scene.root) throw InputError(args->scene, 0, 0, "the scene has no solid to check");
            // Opened before the check runs: a CSV with nowhere to go fails at once, not after the
            // Nef booleans.
            AtomicFile csv(args->csv);
            const reference::CheckReport report =
                reference::RunCheck(*scene.root, args->check, &std::cerr);
            reference::PrintTable(report, std::cout);
            std::ostringstream csvText;
            reference::WriteCsv(report, csvText);
            csv.Write(csvText.str());
            csv.Commit();
            std::cout << "wrote " << args->csv << "\n";
            if (!args->noPlot) {
              // A plot that cannot be drawn is an error: the user asked for it (--no-plot skips
              // it).
              const std::string png = Sibling(args->csv, ".png");
              reference::DrawPlot(args->csv, png);
              std::cout << "wrote " << png << "\n";
            }
            const std::string raysPath = Sibling(args->csv, ".rays");
            std::remove(raysPath.c_str());  // a file from an earlier run would mislead
            if (!report.disagreements.empty()) {
              WriteFileAtomically(raysPath,
                                  [&](std::ostream& f) { reference::WriteRays(report, f); });
              std::cout << report.disagreements.size() << " disagreeing rays written to "
                        << raysPath << "\n";
            }
            if (!report.PolyhedralAgrees()) {
              std::cout << "FAIL: csgrt-polyhedral disagrees with nef\n";
              return 1;
            }
            std::cout << "OK: csgrt-polyhedral agrees with nef on every ray\n";
            return 0;
          }};
}

}  // namespace csgrt::cli

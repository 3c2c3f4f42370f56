// The options of every subcommand that reads a scene (render, spans, check): --format, --facets,
// --polygon-fn,
// --limit NAME=VALUE and --werror, registered by one function and turned into the readers'
// LoadOptions by another, so the commands cannot drift apart. E.g. `csgrt render big.json -o
// big.png --limit maxNodes=1e7`.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "render/readers/scene_load.h"
#include "render/scene.h"

namespace csgrt {

struct SceneOptions {
  std::string format = "auto";
  std::string facets = "exact";
  int polygonFn = LoadOptions{}.polygonFn;  // --polygon-fn
  std::vector<std::string> limits;          // NAME=VALUE, in the order given
  bool werror = false;                      // every warning is an error
};

// Registers --format, --facets, --polygon-fn, --limit and --werror on a subcommand, writing into
// *options (which must outlive the parse).
void AddSceneOptions(CLI::App* command, SceneOptions* options);

// The readers' options. Throws InputError("<command line>", ...) for a bad --limit.
LoadOptions ToLoadOptions(const SceneOptions& options);

// Says once on err, as a `<command line>: warning:`, when an option was given that the scene's
// reader does not read (today --facets=openscad or --polygon-fn on a scene that is not OpenSCAD),
// so nothing given is dropped without a word. Returns how many warnings it printed.
int WarnAboutUnreadSceneOptions(const SceneOptions& options, const Scene& scene, std::FILE* err);

// What every command does once the scene is loaded (LoadScene has printed its warnings): the
// warnings of WarnAboutUnreadSceneOptions, then, under --werror, an InputError on the scene
// (exit status 2) when there was any warning, before anything is rendered or written.
void CheckSceneWarnings(const SceneOptions& options, const Scene& scene, std::FILE* err);

// Applies one "name=value" to limits. Throws InputError("<command line>", ...) naming the
// accepted names for an unknown name, and for a value that is not a positive whole number in
// the limit's range.
void SetSceneLimit(const std::string& assignment, SceneLimits* limits);

// "maxFileBytes, maxWidth, ..." for help texts.
std::string SceneLimitNames();

}  // namespace csgrt

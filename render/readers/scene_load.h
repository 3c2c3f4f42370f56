// Loading a scene file of any supported format: the one entry point the commands use.
//
//   Scene s = LoadScene("examples/classic.json", LoadOptions{});
//
// The reader is chosen by LoadOptions::format, or for "auto" by the file's extension and then by
// its content (a document starting with '{', after comments, is JSON). Every problem with the
// input is a csgrt::InputError (FILE:LINE:COL: message; exit status 2 in the command).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "csg/tree.h"
#include "render/scene.h"

namespace csgrt {

// Limits that keep a hostile or mistaken file from exhausting memory or time. Each one is
// reported by name when exceeded, so a user who needs more knows what to raise.
struct SceneLimits {
  uint64_t maxFileBytes = uint64_t{1} << 30;  // size of the scene file itself (1 GiB)
  int maxWidth = 16384;                       // image.width
  int maxHeight = 16384;                      // image.height
  int64_t maxPixels = int64_t{1} << 26;       // width * height (67 M, e.g. 8192 x 8192)
  int maxSamples = 4096;                      // image.samples (per pixel)
  size_t maxDepth = 1000;                     // nesting depth of the document (JSON levels)
  size_t maxJsonValues = 2'000'000;           // numbers, strings, arrays... in a JSON document
  size_t maxNodes = 2'000'000;                // shapes and operators in the scene tree
  size_t maxMeshVertices = 10'000'000;        // per mesh file
  size_t maxMeshTriangles = 10'000'000;       // per mesh file
};

struct LoadOptions {
  // "auto" (by extension, then by content) or a reader's name: "json".
  std::string format = "auto";
  SceneLimits limits;
  // Reader-specific options go below, one member (or struct) per reader.
  // OpenSCAD (.csg, .scad): "exact" quadrics or "openscad" (tessellated as OpenSCAD 2021 does).
  std::string facets = "exact";
};

// Reads and parses a scene file. Relative file references inside it (meshes) are resolved
// against the scene file's folder.
Scene LoadScene(const std::string& path, const LoadOptions& options = {});

// The whole of a scene file as text: refuses a folder, a file it cannot open or read, and one
// over maxBytes (the maxFileBytes limit), each with an InputError naming the file.
std::string ReadSceneFile(const std::string& path, uint64_t maxBytes);

// The reader names LoadScene accepts in LoadOptions::format, for help texts: "auto, json".
std::string SupportedSceneFormats();

// Compiles scene.root into a CsgTree, turning the tree's CompileError into an InputError at the
// failing node's location (or the scene file's, for nodes without one). An empty scene gives an
// empty tree.
CsgTree CompileSceneTree(const Scene& scene, const CsgTree::Options& options = {});

}  // namespace csgrt

// The one scene builder every reader calls to make a Scene (pbrt-v4's ParserTarget is the
// model): readers parse their syntax and say what they found, at which SourceLoc; the builder
// owns what is the same for every format.
//
//   - limits and node counting (render/readers/limits.h: one wording per limit);
//   - the materials table;
//   - primitive construction with the location attached: a constructor's std::invalid_argument
//     (it validates its own arguments) becomes an InputError at the node, so readers do not
//     repeat the constructors' checks;
//   - meshes: the path resolved against the scene file's folder, maxFileBytes and the mesh
//     limits honoured, the mesh file's own error reported where the scene uses it;
//   - warnings for what is read but not rendered, once per file and field.
#pragma once

#include <cstddef>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/node.h"
#include "primitives/mesh.h"
#include "primitives/polymesh.h"
#include "render/readers/limits.h"
#include "render/scene.h"

namespace csgrt {

class SceneBuilder {
 public:
  // `path` is the scene file (errors name it; meshes are found beside it); `format` goes into
  // Scene::format.
  SceneBuilder(const std::string& path, std::string format, const SceneLimits& limits);

  Scene& scene() { return scene_; }
  const SceneLimits& limits() const { return limits_; }
  const std::string& path() const { return scene_.path; }
  SourceLoc Loc(int line, int column) const { return SourceLoc{scene_.path, line, column}; }

  // ---- limits: each throws the limit's one message at `where` ----
  void CountNode(const SourceLoc& where) {  // maxNodes
    if (++nodes_ > limits_.maxNodes) TooManyNodes(where);
  }
  void CheckDepth(size_t depth, const SourceLoc& where) const {  // maxDepth
    if (depth > limits_.maxDepth) TooDeep(where);
  }
  // The same at a line and column of the scene file: the location is made only for the error,
  // which keeps the recursive readers' frames small and a node's count free of allocation.
  void CountNode(int line, int column) {
    if (++nodes_ > limits_.maxNodes) TooManyNodes(Loc(line, column));
  }
  void CheckDepth(size_t depth, int line, int column) const {
    if (depth > limits_.maxDepth) TooDeep(Loc(line, column));
  }
  // A mesh of this size (a polyhedron, a tessellation) before it is allocated.
  void CheckMeshSize(uint64_t vertices, uint64_t triangles, const SourceLoc& where,
                     std::string_view what) const;

  // ---- materials ----
  int AddMaterial(Material m);
  // The index of the material named `name`, or -1.
  int FindMaterial(const std::string& name) const;
  // The material named m.name, added first if there is none yet.
  int InternMaterial(const Material& m);

  // ---- nodes: each takes where it was written ----
  // Calls make() (which constructs the primitive); its std::invalid_argument is an InputError.
  template <class F>
  NodePtr Primitive(const SourceLoc& where, F&& make, int material = kNoMaterial) {
    std::shared_ptr<const csgrt::Primitive> p;
    try {
      p = make();
    } catch (const std::invalid_argument& e) {
      throw InputError(where, e.what());
    }
    return Leaf(std::move(p), where, material);
  }
  template <class P, class... Args>
  NodePtr Make(const SourceLoc& where, Args&&... args) {
    return Primitive(where, [&] { return std::make_shared<P>(std::forward<Args>(args)...); });
  }
  NodePtr Leaf(std::shared_ptr<const csgrt::Primitive> p, const SourceLoc& where,
               int material = kNoMaterial);
  NodePtr Operator(NodeKind kind, std::vector<NodePtr> children, const SourceLoc& where);
  // The node under a transform; a matrix that is not affine and invertible is an InputError.
  NodePtr Transformed(NodePtr node, const Mat4& m, const SourceLoc& where);

  // ---- meshes ----
  // `name` as written in the scene, relative to the scene file's folder unless absolute.
  std::string ResolvePath(const std::string& name) const;
  // Reads a mesh file named at `where` under the limits. A file that is not there is an
  // InputError at `where`; a problem inside the file is one at its own FILE:LINE:COL, with
  // "(mesh used at WHERE)" after the message.
  PolyMesh ReadMesh(const std::string& name, const SourceLoc& where);
  // ReadMesh, and the mesh must be a closed solid (an InputError on the mesh file otherwise).
  std::shared_ptr<Mesh> ReadSolidMesh(const std::string& name, const SourceLoc& where);
  // A closed solid from a mesh (a polyhedron, a mesh file); a mesh that is not is an InputError
  // at `where`, prefixed by `what`.
  NodePtr SolidMesh(PolyMesh mesh, const SourceLoc& where, std::string_view what);

  // ---- warnings ----
  // Says once per `field` and file that it is read but not rendered; later uses stay silent.
  void NotRendered(const SourceLoc& where, std::string_view field, const std::string& why);
  // A warning about the model itself (what OpenSCAD warns about: a child a primitive drops, a
  // 2-D object in a 3-D operation), once per location and message.
  void Warn(const SourceLoc& where, std::string message);

  // The scene, with the warnings of the mesh files it read.
  Scene Finish();

 private:
  [[noreturn]] void TooManyNodes(const SourceLoc& where) const;
  [[noreturn]] void TooDeep(const SourceLoc& where) const;
  // The file `name` (at `where`) stands for; an InputError at `where` if it is not there.
  std::string MeshPath(const std::string& name, const SourceLoc& where) const;
  [[noreturn]] static void MeshFailed(const InputError& e, const SourceLoc& where);

  Scene scene_;
  SceneLimits limits_;
  size_t nodes_ = 0;
  std::unordered_map<std::string, int> materialByName_;
  void Add(Warning w);
  std::set<std::string> warned_;  // file and field of each warning given
  std::vector<Warning> meshWarnings_;
};

}  // namespace csgrt

#include "render/readers/scene_builder.h"

#include <filesystem>

#include "render/readers/mesh_io.h"
#include "render/readers/numbers.h"

namespace csgrt {

SceneBuilder::SceneBuilder(const std::string& path, std::string format, const SceneLimits& limits)
    : limits_(limits) {
  scene_.path = path;
  scene_.format = std::move(format);
}

void SceneBuilder::TooManyNodes(const SourceLoc& where) const {
  ThrowLimitExceeded(where, "the scene has too many shapes and operators", "maxNodes",
                     limits_.maxNodes);
}

void SceneBuilder::TooDeep(const SourceLoc& where) const {
  ThrowLimitExceeded(where, "the scene is nested too deeply", "maxDepth", limits_.maxDepth);
}

void SceneBuilder::CheckMeshSize(uint64_t vertices, uint64_t triangles, const SourceLoc& where,
                                 std::string_view what) const {
  CheckLimit(vertices, limits_.maxMeshVertices, "maxMeshVertices", where,
             std::string(what) + " has " + std::to_string(vertices) + " vertices");
  CheckLimit(triangles, limits_.maxMeshTriangles, "maxMeshTriangles", where,
             std::string(what) + " has " + std::to_string(triangles) + " triangles");
}

int SceneBuilder::AddMaterial(Material m) {
  const int index = static_cast<int>(scene_.materials.size());
  materialByName_.emplace(m.name, index);
  scene_.materials.push_back(std::move(m));
  return index;
}

int SceneBuilder::FindMaterial(const std::string& name) const {
  const auto it = materialByName_.find(name);
  return it == materialByName_.end() ? -1 : it->second;
}

int SceneBuilder::InternMaterial(const Material& m) {
  const int found = FindMaterial(m.name);
  return found >= 0 ? found : AddMaterial(m);
}

NodePtr SceneBuilder::Leaf(std::shared_ptr<const csgrt::Primitive> p, const SourceLoc& where,
                           int material) {
  NodePtr n = MakePrimitive(std::move(p), material);
  n->origin = where;
  return n;
}

NodePtr SceneBuilder::Operator(NodeKind kind, std::vector<NodePtr> children,
                               const SourceLoc& where) {
  NodePtr n = MakeOperator(kind, std::move(children));
  n->origin = where;
  return n;
}

NodePtr SceneBuilder::Transformed(NodePtr node, const Mat4& m, const SourceLoc& where) {
  if (!m.allFinite()) throw InputError(where, "the transform is not finite");
  if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw InputError(where,
                     "projective matrices (last row other than [0, 0, 0, 1]) are not supported");
  try {
    return csgrt::Transformed(std::move(node), Transform(m));
  } catch (const std::invalid_argument&) {
    throw InputError(where, "the transform is singular (determinant " +
                                FormatNumber(m.topLeftCorner<3, 3>().determinant()) +
                                "): it flattens the solid");
  }
}

std::string SceneBuilder::ResolvePath(const std::string& name) const {
  std::filesystem::path p(name);
  if (p.is_relative()) p = std::filesystem::path(scene_.path).parent_path() / p;
  return p.string();
}

std::string SceneBuilder::MeshPath(const std::string& name, const SourceLoc& where) const {
  if (name.empty()) throw InputError(where, "the mesh file name is empty");
  const std::string path = ResolvePath(name);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(where, "mesh file " + Quote(name) + " not found (looked for " +
                                Quote(std::filesystem::absolute(path, ec).string()) +
                                "; relative paths start at the scene file's folder)");
  return path;
}

[[noreturn]] void SceneBuilder::MeshFailed(const InputError& e, const SourceLoc& where) {
  throw InputError(e.where(), e.message() + " (mesh used at " + where.ToString() + ")");
}

PolyMesh SceneBuilder::ReadMesh(const std::string& name, const SourceLoc& where) {
  const std::string path = MeshPath(name, where);
  try {
    return LoadMesh(path, MeshLimitsOf(limits_), &meshWarnings_);
  } catch (const InputError& e) {
    MeshFailed(e, where);
  }
}

std::shared_ptr<Mesh> SceneBuilder::ReadSolidMesh(const std::string& name, const SourceLoc& where) {
  const std::string path = MeshPath(name, where);
  try {
    return LoadSolidMesh(path, MeshLimitsOf(limits_), &meshWarnings_);
  } catch (const InputError& e) {
    MeshFailed(e, where);
  }
}

NodePtr SceneBuilder::SolidMesh(PolyMesh mesh, const SourceLoc& where, std::string_view what) {
  try {
    return Leaf(std::make_shared<Mesh>(std::move(mesh)), where);
  } catch (const std::invalid_argument& e) {
    throw InputError(where, std::string(what) + " is not a closed solid: " + e.what());
  }
}

void SceneBuilder::NotRendered(const SourceLoc& where, std::string_view field,
                               const std::string& why) {
  Add(Warning{where, std::string(field) + " is not rendered yet: " + why});
}

void SceneBuilder::Warn(const SourceLoc& where, std::string message) {
  const std::string key = where.ToString() + '\n' + message;
  if (warned_.insert(key).second) scene_.warnings.push_back(Warning{where, std::move(message)});
}

void SceneBuilder::Add(Warning w) {
  // Once per file and field: the message up to its reason names the field.
  const std::string key = w.where.file + '\n' + w.message.substr(0, w.message.find(':'));
  if (warned_.insert(key).second) scene_.warnings.push_back(std::move(w));
}

Scene SceneBuilder::Finish() {
  for (Warning& w : meshWarnings_) Add(std::move(w));
  meshWarnings_.clear();
  return std::move(scene_);
}

}  // namespace csgrt

// libFuzzer harness: the mesh readers (render/readers/mesh_io.h), OBJ, OFF or STL by the first byte
// (STL: ASCII or binary by size, as the reader decides). A parsed mesh is then validated as a
// solid (std::invalid_argument is the documented answer for an open one) and shot at.
#include <memory>
#include <stdexcept>

#include "csg/base/input_error.h"
#include "csg/node.h"
#include "primitives/mesh.h"
#include "render/readers/mesh_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace csgrt;
  if (size == 0) return 0;
  const MeshFormat format = data[0] % 3 == 0   ? MeshFormat::kObj
                            : data[0] % 3 == 1 ? MeshFormat::kOff
                                               : MeshFormat::kStl;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  MeshLimits limits;
  limits.maxVertices = 20000;
  limits.maxTriangles = 40000;
  PolyMesh m;
  try {
    m = ParseMesh(bytes, format, "fuzz.mesh", limits);
  } catch (const InputError&) {
    return 0;
  }
  for (const auto& tri : m.triangles)
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= m.vertices.size()) fuzz::Fail("triangle index out of range");
  for (const Vec3& v : m.vertices)
    if (!v.allFinite()) fuzz::Fail("a vertex is not finite");
  std::shared_ptr<Mesh> solid;
  try {
    solid = std::make_shared<Mesh>(std::move(m));
  } catch (const std::invalid_argument&) {
    return 0;  // not a closed, oriented solid
  }
  fuzz::ShootRays(CsgTree(*MakePrimitive(solid)));
  return 0;
}

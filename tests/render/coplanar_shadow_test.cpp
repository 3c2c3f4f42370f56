// Shadow rays on unions whose operands share coplanar faces (two overlapping boxes with one top
// plane, OpenSCAD's minkowski() results, pockets cut by two cutters with one floor): the ray from
// a hit on one operand's face also leaves the other operand's coincident face at t ~ 0, and that
// face must not count as a blocker.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include "golden/test_scenes.h"
#include "primitives/mesh.h"
#include "primitives/test_meshes.h"
#include "render/shadow_rays.h"

namespace csgrt {
namespace {

using namespace testscenes;
using namespace csgrt::testing;

// A closed triangle mesh of the box [lo, hi] (outward, counter-clockwise).
NodePtr MeshBoxNode(const Vec3& lo, const Vec3& hi) {
  return MakePrimitive(std::make_shared<Mesh>(BoxMesh(lo, hi)));
}

// A scene around root, lit from above and from the side, seen obliquely from above.
Scene LitFromAbove(NodePtr root, const Vec3& center, double size) {
  Scene s;
  s.camera = LookAt(center + size * Vec3(1.1, 1.6, 2.3), center, 40);
  s.cameraGiven = true;
  s.lights.push_back(PointLight(center + size * Vec3(0.3, 0.2, 3), Vec3(50, 50, 50)));
  s.lights.push_back(DirectionalLight(Vec3(-0.2, -0.3, -1), Vec3(0.5, 0.5, 0.5)));
  s.root = std::move(root);
  return s;
}

// Two boxes overlapping in x, one top and one bottom plane (z = 0, z = 1), the second reached
// through a transform (so its faces' t round differently), both turned together.
Scene OverlappingBoxes(bool meshes) {
  auto box = [&](const Vec3& lo, const Vec3& hi) {
    return meshes ? MeshBoxNode(lo, hi) : BoxNode(lo, hi);
  };
  NodePtr a = box(Vec3(0, 0, 0), Vec3(2, 2, 1));
  NodePtr b = Transformed(
      Transformed(box(Vec3(-1, -1, -1), Vec3(1, 1, 1)), Transform::Scale(Vec3(1, 1, 0.5))),
      Transform::Translate(Vec3(2.1, 1.3, 0.5)));
  NodePtr u = Transformed(MakeUnion(Nodes(std::move(a), std::move(b))),
                          Transform::Rotate(Vec3(0.3, 1, 0.2), 23));
  return LitFromAbove(std::move(u), Vec3(1.5, 1, 0.5), 3);
}

// A block with a pocket cut by two overlapping cutters whose floors share one plane.
Scene TwoCuttersOneFloor() {
  NodePtr block = BoxNode(Vec3(-2, -2, -1), Vec3(2, 2, 1));
  NodePtr c1 = Transformed(BoxNode(Vec3(-0.5, -0.5, -0.25), Vec3(0.5, 0.5, 0.25)),
                           Transform::Translate(Vec3(-0.7, -0.1, 1)));
  NodePtr c2 = Transformed(BoxNode(Vec3(-0.5, -0.5, -0.3), Vec3(0.5, 0.5, 0.3)),
                           Transform::Translate(Vec3(0.1, 0.2, 1.05)));
  NodePtr d = MakeDifference(Nodes(std::move(block), std::move(c1), std::move(c2)));
  return LitFromAbove(Transformed(std::move(d), Transform::Rotate(Vec3(1, 0.4, 0.1), 17)),
                      Vec3(0, 0, 0), 4);
}

// The rule by surface tag alone: over the whole line, the own leaf's boundary nearest t = 0 is
// the origin's crossing and every other boundary in (0, t_light) blocks. It must show
// self-shadowed rays here, or the count below proves nothing.
ShadowResult TagOnlyShadow(const CsgTree& tree, const Vec3& p, const Boundary& own, const Vec3& d,
                           double tl, TraceScratch& s) {
  ShadowResult res;
  tree.Spans(Ray{p, d}, TRange{-kInf, tl}, s.spans, s.eval);
  const SpanList& l = s.spans;
  size_t ownK = 2 * l.size();
  double ownDist = kInf;
  for (size_t k = 0; k < 2 * l.size(); ++k)
    if (l.BoundaryAt(k).leaf == own.leaf && std::abs(l.BoundaryAt(k).t) < ownDist) {
      ownDist = std::abs(l.BoundaryAt(k).t);
      ownK = k;
    }
  for (size_t k = 0; k < 2 * l.size(); ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (k != ownK && b.IsSurface() && b.t > 0 && b.t < tl) {
      res.blocked = true;
      res.blocker = b;
      break;
    }
  }
  return res;
}

TEST(CoplanarShadows, NoSelfShadowOnSharedFaces) {
  // Shadow rays toward each light and a few more directions above; a self-shadowed ray is blocked
  // within a hair of its start, on any leaf.
  const std::vector<Vec3> kAbove = {Vec3(0.1, 0.2, 1), Vec3(1, 2, 3), Vec3(-2, 1, 0.5)};
  std::vector<std::pair<const char*, Scene>> scenes;
  scenes.emplace_back("boxes", OverlappingBoxes(false));
  scenes.emplace_back("mesh-boxes", OverlappingBoxes(true));
  scenes.emplace_back("two-cutters", TwoCuttersOneFloor());
  uint64_t tagOnly = 0;
  for (const auto& [name, scene] : scenes) {
    const ShadowRayCount c =
        CountShadowRays(scene, 120, 90, kAbove, SelfShadowBy::kAnyLeaf, RendererShadow);
    const ShadowRayCount naive =
        CountShadowRays(scene, 120, 90, kAbove, SelfShadowBy::kAnyLeaf, TagOnlyShadow);
    std::printf("%-12s %llu shadow rays: %llu self-shadowed (by tag only: %llu), %llu blocked\n",
                name, static_cast<unsigned long long>(c.rays),
                static_cast<unsigned long long>(c.selfShadowed),
                static_cast<unsigned long long>(naive.selfShadowed),
                static_cast<unsigned long long>(c.blocked));
    EXPECT_EQ(c.selfShadowed, 0u) << name;
    EXPECT_GT(c.rays, 5000u) << name;
    tagOnly += naive.selfShadowed;
  }
  EXPECT_GT(tagOnly, 100u);  // the count can fail
}

}  // namespace
}  // namespace csgrt

// Counting shadow rays cast the way the renderer casts them, to show that a shadow rule finds no
// blocker at a ray's own start (render_test.cpp on whole scenes, coplanar_shadow_test.cpp on
// shared faces). The hair that classifies a blocker as the start itself, 1e-9 of the scene's
// size, only sorts outcomes for the tests: the renderer's rule uses no tolerance.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "render/camera.h"
#include "render/scene.h"
#include "render/shading.h"

namespace csgrt::testing {

struct ShadowRayCount {
  uint64_t rays = 0, blocked = 0;
  uint64_t selfShadowed = 0;  // blocked within a hair of the ray's start
};

// Which blockers within the hair count as self-shadowing: only the hit's own leaf, or any leaf
// (a coincident face of another operand).
enum class SelfShadowBy { kOwnLeaf, kAnyLeaf };

// From the visible hit at every pixel centre of a w x h view, a shadow ray toward each light and
// toward each of extraDirections (unbounded), where the surface faces it, through
// shadow(tree, p, hit, d, t_light, scratch).
template <class ShadowFn>
ShadowRayCount CountShadowRays(const Scene& scene, int w, int h,
                               const std::vector<Vec3>& extraDirections, SelfShadowBy by,
                               ShadowFn shadow) {
  const CsgTree tree(*scene.root);
  const ViewCamera cam(scene.camera, w, h);
  TraceScratch s;
  const double hair = 1e-9 * tree.Bounds().Scale();
  std::vector<Vec3> dirs = extraDirections;
  for (const Light& l : scene.lights)
    if (l.kind == Light::Kind::kDirectional) dirs.push_back(-l.direction);
  ShadowRayCount c;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Ray r = cam.Generate(x + 0.5, y + 0.5);
      Boundary hit;
      if (!FindVisibleHit(tree, r, cam.TMin(), s, &hit)) continue;
      const Vec3 p = r.At(hit.t);
      Vec3 n = tree.WorldNormal(r, hit);
      if (n.dot(r.d) > 0) n = -n;
      std::vector<std::pair<Vec3, double>> rays;
      for (const Light& l : scene.lights)
        if (l.kind == Light::Kind::kPoint) rays.push_back({l.position - p, 1.0});
      for (const Vec3& d : dirs)
        if (d.squaredNorm() > 0) rays.push_back({d, kInf});
      for (const auto& [d, tl] : rays) {
        if (!(n.dot(d) > 0)) continue;  // the renderer casts no shadow ray there
        ++c.rays;
        const ShadowResult res = shadow(tree, p, hit, d, tl, s);
        c.blocked += res.blocked;
        if (res.blocked && (by == SelfShadowBy::kAnyLeaf || res.blocker.leaf == hit.leaf) &&
            std::abs(res.blocker.t) * d.norm() < hair)
          ++c.selfShadowed;
      }
    }
  return c;
}

// The renderer's own shadow rule, in the form CountShadowRays calls.
inline ShadowResult RendererShadow(const CsgTree& tree, const Vec3& p, const Boundary& own,
                                   const Vec3& d, double tl, TraceScratch& s) {
  return TraceShadow(tree, SurfaceLeaves(tree), p, own, d, tl, s);
}

}  // namespace csgrt::testing

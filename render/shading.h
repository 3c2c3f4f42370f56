// What a ray sees and how it is lit: the visible hit, the shadow test and Lambertian shading.
// The renderer (render/renderer.h) calls these per sample; the tests call them directly.
#pragma once

#include <cstdint>
#include <vector>

#include "csg/tree.h"
#include "render/scene.h"

namespace csgrt {

// Reusable per-thread state: no allocation per ray once warmed up.
struct TraceScratch {
  EvalScratch eval;
  SpanList spans;
  uint64_t primaryRays = 0;
  uint64_t shadowRays = 0;
};

// The visible hit along r within [tmin, inf]: the first real surface boundary of the solid's
// spans (when the ray starts inside a solid, its first span begins at tmin on no surface and the
// visible hit is that span's out boundary), or the closest surface (triangle) if nearer.
// Computes no normal. Returns false on a miss.
bool FindVisibleHit(const CsgTree& tree, const Ray& r, double tmin, TraceScratch& s, Boundary* hit);

// The leaves that are surfaces rather than solids (triangles): they occlude shadow rays too.
std::vector<uint32_t> SurfaceLeaves(const CsgTree& tree);

// The shadow test, with no epsilon. Rule (the one place it is written down):
//
//   The shadow ray starts exactly at the hit point p, on surface `own`, and runs to the light
//   at t_light (t_light = 1 for a point light, the ray's direction being light - p; inf for a
//   directional light). Its spans are evaluated over the whole line up to the light,
//   [-inf, t_light], so that the crossing of `own` at p shows up as a boundary at t ~ 0 on
//   whichever side rounding put it (-1e-16 or +1e-16), instead of being clipped away.
//   p is blocked iff the open segment (0, t_light) crosses a surface boundary other than that
//   crossing, where "that crossing" is the boundary of own's leaf nearest to t = 0.
//
//        own at ~0                      blocker
//   -inf ----[=====|====]--------------[=======]----- light(t_light)
//                  ^ skipped (nearest boundary of own's leaf)  ^ counts: 0 < t < t_light
//
// Why it is safe: the merge reproduces the primary ray's surface as one boundary within
// rounding of t = 0, and only that one is skipped, so a concave leaf (torus, mesh, a cavity's
// far wall) that the ray meets again further on still shadows. Matching the leaf and not the
// face keeps a hit near a box's or a mesh's edge from seeing the neighbouring face at t ~ 0
// as a blocker. A light inside a solid lights that solid's inner walls (no surface between).
// Surfaces (triangles) are planar: a ray from a point on one never meets it again, so the own
// triangle is skipped outright and other triangles block at hits in (0, t_light).
struct ShadowResult {
  bool blocked = false;
  Boundary blocker;  // the first blocking boundary (for tests and debugging)
};
// The surfaces are tested through the tree's surface BVH (CsgTree::SurfaceOccluded).
ShadowResult TraceShadow(const CsgTree& tree, const Vec3& p, const Boundary& own,
                         const Vec3& toLight, double tLight, TraceScratch& s);
// The same rule with the surfaces in surfaceLeaves tested one by one (a subset, or the loop the
// BVH query equals).
ShadowResult TraceShadow(const CsgTree& tree, const std::vector<uint32_t>& surfaceLeaves,
                         const Vec3& p, const Boundary& own, const Vec3& toLight, double tLight,
                         TraceScratch& s);

// Ambient + Lambert over the scene's lights, with optional shadows.
class Shader {
 public:
  Shader(const Scene& scene, const CsgTree& tree, bool shadows);
  // Radiance at the visible hit of primary ray r.
  Vec3 Shade(const Ray& r, const Boundary& hit, TraceScratch& s) const;
  // The same for one light only, without ambient (the seed's linearity checks).
  Vec3 LightContribution(const Light& light, const Vec3& p, const Vec3& n, const Vec3& kd,
                         const Boundary& hit, TraceScratch& s) const;
  Vec3 Diffuse(const Boundary& hit) const;
  bool shadows() const { return shadows_; }

 private:
  const Scene& scene_;
  const CsgTree& tree_;
  bool shadows_;
  std::vector<Vec3> diffuse_;  // by material index
  Vec3 defaultDiffuse_;
};

}  // namespace csgrt

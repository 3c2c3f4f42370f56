// What a ray sees and how it is lit: the visible hit, the shadow test, Phong shading and the
// recursive reflected and refracted rays. The renderer (render/renderer.h) calls Shader::Shade
// per sample; the tests call these directly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "csg/packet/packet_tracer.h"
#include "csg/tree.h"
#include "render/scene.h"

namespace csgrt {

// Reusable per-thread state: no allocation per ray once warmed up.
struct TraceScratch {
  EvalScratch eval;
  PacketScratch packets;
  SpanList spans;
  uint64_t primaryRays = 0;
  uint64_t shadowRays = 0;
  uint64_t secondaryRays = 0;  // reflected and refracted rays traced
  // Shader::ShadePacket's shadow factors, lane by light.
  std::vector<Vec3> lightFactors;
  std::vector<uint8_t> lightKnown;
};

// The visible hit along r within [tmin, inf]: the first real surface boundary of the solid's
// spans (when the ray starts inside a solid, its first span begins at tmin on no surface and the
// visible hit is that span's out boundary), or the closest surface (triangle) if nearer.
// Computes no normal. Returns false on a miss.
bool FindVisibleHit(const CsgTree& tree, const Ray& r, double tmin, TraceScratch& s, Boundary* hit);

// FindVisibleHit on the lanes of a packet of rays, each from its tMin: bit i of the result and
// hits[i] are what FindVisibleHit(tree, rays.RayAt(i), rays.tMin[i], s, &hits[i]) gives.
uint32_t FindVisibleHits(const CsgTree& tree, const PacketTracer& packets,
                         const simd::RayPacket& rays, uint32_t active, TraceScratch& s,
                         Boundary* hits);

// The visible hit of a secondary ray that starts exactly at a point on surface `from` (a
// reflected or refracted ray, or one leg of a shadow ray through transparent blockers), with no
// epsilon, by the shadow rule below: the crossing of from's leaf nearest t = 0 is the origin's
// own and is skipped; any other boundary with t > 0 is a hit, so a concave leaf (torus, mesh,
// a cavity's far wall) that the ray meets again further on is seen. The own crossing is found
// in a small window around t = 0 (widened to the whole line when it is not there), and the hit
// is the first one past it. A planar surface (triangle) is never met again by a ray from it.
bool FindVisibleHitFrom(const CsgTree& tree, const Ray& r, const Boundary& from, TraceScratch& s,
                        Boundary* hit);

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

// d reflected about the unit normal n (same length as d).
inline Vec3 Reflect(const Vec3& d, const Vec3& n) { return d - 2 * d.dot(n) * n; }
// Snell's law: the unit direction refracted from unit d through a surface whose unit normal n
// faces the incoming ray (n.d <= 0), from index n1 into n2; false on total internal reflection.
bool Refract(const Vec3& d, const Vec3& n, double n1, double n2, Vec3* t);

// What the shader does beyond the scene: shadows, and the recursion of reflected and refracted
// rays. A ray is traced while its depth is at most `bounces` (the primary ray's hit is depth 0)
// and its weight, the product of the reflective or transparent colours along the way (each
// by its largest component; in MIT scenes by its length, as the course's traceRay does), is at
// least `weight`.
struct ShadeOptions {
  bool shadows = true;
  int bounces = -1;    // < 0: the format's default (kDefaultBounces)
  double weight = -1;  // < 0: the format's default (kDefaultWeight)
};
// Whether any material of the scene sends a recursive ray: a plain material with a reflective or
// transparent colour (Fresnel only scales those). Without one, --bounces and --weight change
// nothing.
bool HasRecursiveMaterial(const Scene& scene);
// What `csgrt render` says (a warning, not an error) when --bounces or --weight is given for a
// scene without such a material; empty when they can change the image or neither is given.
std::string UnusedRecursionWarning(const Scene& scene, bool bouncesGiven, bool weightGiven);

// MIT 6.837 scenes: no recursion unless -bounces asks (the course's default), no weight cut-off.
// Other scenes: POV-Ray's defaults, max_trace_level 5 and adc_bailout 1/255.
inline constexpr int kDefaultBouncesMit = 0;
inline constexpr int kDefaultBounces = 5;
inline constexpr double kDefaultWeightMit = 0;
inline constexpr double kDefaultWeight = 1.0 / 255;

// Shading (the one place the formulas are written down). At a hit p with unit normal n turned
// towards the viewer, v = -d / |d|, and per light its unit direction l and colour L (a point
// light's attenuated), with h = (l + v) / |l + v|:
//
//   colour = ambient * kd
//          + sum over lights that the shadow test lets through:
//                kd * L * max(0, n.l)  +  ks * L * max(0, n.h)^e
//          + kr * trace(reflected ray)  +  kt * trace(refracted ray)
//
// The specular term is Blinn's half-vector form of Phong's ("the Blinn-Torrance version of
// Phong", the course's glSetMaterial notes, which OpenGL's preview uses), not multiplied by the
// diffuse cosine and not lit by the ambient light (the course's ambient term is ambient * kd).
// MIT scenes add it for every light, as the course's PhongMaterial::Shade does (it receives the
// light and has no n.l test); JSON and OpenSCAD scenes only for lights on the lit side (n.l > 0),
// with e = "shininess", where shininess 0 means no highlight at all.
// Refraction follows Snell's law with total internal reflection (no transmitted ray). The
// indices: MIT scenes by the course's rule (entering when n faces the ray: 1 -> ior, else
// ior -> 1); other scenes by the media on both sides read from the spans (CsgTree::MediumAt).
// With "fresnel", kr and kt are scaled by Schlick's reflectance R and 1 - R; on total internal
// reflection a JSON scene's kt goes to the reflection (POV-Ray's rule), an MIT scene's is lost.
// Shadows: MIT scenes as the course's handout (any object blocks a light, transparent or not);
// other scenes multiply the light by the transparent colour at each blocker surface crossed (a
// glass ball crossed in and out: kt^2), opaque blockers stop it (POV-Ray's filtered shadows).
class Shader {
 public:
  Shader(const Scene& scene, const CsgTree& tree, bool shadows);
  Shader(const Scene& scene, const CsgTree& tree, const ShadeOptions& options);
  // Radiance at the visible hit of primary ray r, secondary rays included.
  Vec3 Shade(const Ray& r, const Boundary& hit, TraceScratch& s) const;
  // Shade for up to kPacketLanes primary rays at once: out[i] = Shade(rays[i], hits[i], s) for
  // each i < count whose bit is set in found (the others are left alone). The shadow rays
  // towards each light from the lit hits are traced as one packet through packets.
  void ShadePacket(const PacketTracer& packets, const Ray* rays, const Boundary* hits,
                   uint32_t found, size_t count, Vec3* out, TraceScratch& s) const;
  // Radiance along primary ray r from tmin: Shade at its visible hit, the background on a miss.
  Vec3 Trace(const Ray& r, double tmin, TraceScratch& s) const;
  // The same for one light only, without ambient (the seed's linearity checks).
  Vec3 LightContribution(const Light& light, const Vec3& p, const Vec3& n, const Vec3& kd,
                         const Boundary& hit, TraceScratch& s) const;
  Vec3 Diffuse(const Boundary& hit) const;
  bool shadows() const { return shadows_; }
  int bounces() const { return bounces_; }
  double weight() const { return weight_; }
  // The light that reaches p from a light at toLight (t_light as in TraceShadow) through the
  // scene's blockers, as a factor per channel (1: unblocked, 0: in shadow).
  Vec3 ShadowFactor(const Vec3& p, const Boundary& own, const Vec3& toLight, double tLight,
                    TraceScratch& s) const;

 private:
  // Shadow factors already traced for one hit, by light index: factor[l] where known[l].
  struct KnownShadows {
    const Vec3* factor;
    const uint8_t* known;
  };
  // ShadowFactor for a shadow ray the any-hit test found blocked.
  Vec3 BlockedFactor(const Vec3& p, const Boundary& own, const Vec3& toLight, double tLight,
                     TraceScratch& s) const;
  Vec3 ShadeAt(const Ray& r, const Boundary& hit, int depth, double weight, TraceScratch& s) const;
  // ShadeAt at point p with outward normal nOut, the face seen from a side that is lit.
  Vec3 ShadeSurface(const Ray& r, const Boundary& hit, const Vec3& p, const Vec3& nOut, int depth,
                    double weight, TraceScratch& s, const KnownShadows* shadows) const;
  Vec3 ShadePlain(const Material& m, const Ray& r, const Vec3& p, const Vec3& nOut,
                  const Boundary& hit, int depth, double weight, TraceScratch& s,
                  const KnownShadows* shadows) const;
  Vec3 TraceFrom(const Ray& r, const Boundary& from, int depth, double weight,
                 TraceScratch& s) const;
  const Material& MaterialAt(int index) const;
  double IorOf(int medium) const;

  const Scene& scene_;
  const CsgTree& tree_;
  bool shadows_;
  bool mit_;  // the MIT 6.837 course's conventions
  int bounces_;
  double weight_;
  bool transparentBlockers_ = false;  // a material lets light through shadow rays
  std::vector<Vec3> diffuse_;         // by material index
  Vec3 defaultDiffuse_;
  Material default_;
};

}  // namespace csgrt

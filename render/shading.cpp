#include "render/shading.h"

#include <cmath>

namespace csgrt {

bool FindVisibleHit(const CsgTree& tree, const Ray& r, double tmin, TraceScratch& s,
                    Boundary* hit) {
  ++s.primaryRays;
  // The first span's in, or its out when the ray starts inside (we see the inner wall), read
  // without building the full span list.
  bool found = tree.FirstHit(r, TRange{tmin, kInf}, hit, s.eval);
  double t;
  uint32_t leaf, face;
  if (tree.SurfaceHit(r, TRange{tmin, found ? hit->t : kInf}, &t, &leaf, &face) &&
      (!found || t < hit->t)) {
    *hit = Boundary{t, leaf, face, false};
    found = true;
  }
  return found;
}

std::vector<uint32_t> SurfaceLeaves(const CsgTree& tree) {
  std::vector<uint32_t> ids;
  const auto& leaves = tree.Leaves();
  for (uint32_t i = 0; i < leaves.size(); ++i)
    if (!leaves[i].primitive->IsSolid()) ids.push_back(i);
  return ids;
}

ShadowResult TraceShadow(const CsgTree& tree, const Vec3& p, const Boundary& own,
                         const Vec3& toLight, double tLight, TraceScratch& s) {
  ++s.shadowRays;
  ShadowResult res;
  const Ray ray{p, toLight};
  res.blocked = tree.Occluded(ray, tLight, own.leaf, s.eval, &res.blocker) ||
                tree.SurfaceOccluded(ray, tLight, own.leaf, &res.blocker);
  return res;
}

ShadowResult TraceShadow(const CsgTree& tree, const std::vector<uint32_t>& surfaceLeaves,
                         const Vec3& p, const Boundary& own, const Vec3& toLight, double tLight,
                         TraceScratch& s) {
  ++s.shadowRays;
  ShadowResult res;
  const Ray ray{p, toLight};
  // The rule above on the solids' spans (CsgTree::Occluded evaluates it exactly, in a small
  // window around t = 0 first).
  if (tree.Occluded(ray, tLight, own.leaf, s.eval, &res.blocker)) {
    res.blocked = true;
    return res;
  }
  const auto& leaves = tree.Leaves();
  for (uint32_t id : surfaceLeaves) {
    if (id == own.leaf) continue;
    const CompiledLeaf& l = leaves[id];
    const TRange range{0, tLight};
    if (!l.worldBounds.IntersectP(ray, range, nullptr, nullptr)) continue;
    double t;
    uint32_t face;
    if (l.primitive->Hit(l.identity ? ray : l.objectFromWorld.Apply(ray), range, &t, &face) &&
        t > 0 && t < tLight) {
      res.blocked = true;
      res.blocker = Boundary{t, id, face, false};
      return res;
    }
  }
  return res;
}

Shader::Shader(const Scene& scene, const CsgTree& tree, bool shadows)
    : scene_(scene),
      tree_(tree),
      shadows_(shadows && !scene.lights.empty()),
      defaultDiffuse_(Material{}.diffuse) {
  for (const Material& m : scene.materials) diffuse_.push_back(m.diffuse);
}

Vec3 Shader::Diffuse(const Boundary& hit) const {
  const int m = tree_.MaterialOf(hit);
  return m >= 0 && static_cast<size_t>(m) < diffuse_.size() ? diffuse_[m] : defaultDiffuse_;
}

Vec3 Shader::LightContribution(const Light& light, const Vec3& p, const Vec3& n, const Vec3& kd,
                               const Boundary& hit, TraceScratch& s) const {
  Vec3 toLight;
  double tLight;
  Vec3 radiance;
  if (light.kind == Light::Kind::kPoint) {
    toLight = light.position - p;  // unnormalized: the light is at t = 1
    tLight = 1;
    const double r = toLight.norm();
    if (!(r > 0)) return Vec3::Zero();
    const Vec3& a = light.attenuation;
    radiance = light.color / (a.x() + a.y() * r + a.z() * r * r);
  } else {
    toLight = -light.direction;
    tLight = kInf;
    radiance = light.color;
  }
  const double cosine = n.dot(toLight.normalized());
  if (!(cosine > 0)) return Vec3::Zero();  // facing away: no shadow ray needed
  if (shadows_ && TraceShadow(tree_, p, hit, toLight, tLight, s).blocked) return Vec3::Zero();
  return cosine * kd.cwiseProduct(radiance);
}

Vec3 Shader::Shade(const Ray& r, const Boundary& hit, TraceScratch& s) const {
  const Vec3 p = r.At(hit.t);
  Vec3 n = tree_.WorldNormal(r, hit);
  // A face seen from behind (a cut interior, the inner wall around a camera inside a solid, the
  // back of a triangle) is lit as the side the viewer sees; scenes that ask for the MIT 6.837
  // convention (shadeBack off) show it black.
  if (n.dot(r.d) > 0) {
    if (!scene_.shadeBack) return Vec3::Zero();
    n = -n;
  }
  const Vec3 kd = Diffuse(hit);
  Vec3 c = scene_.ambient.cwiseProduct(kd);
  for (const Light& l : scene_.lights) c += LightContribution(l, p, n, kd, hit, s);
  return c;
}

}  // namespace csgrt

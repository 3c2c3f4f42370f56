#include "render/shading.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "render/material.h"

namespace csgrt {

namespace {

// FindVisibleHitFrom first looks for the origin's own crossing within t in [-h, h], h this
// fraction of the scene's scale along the ray (a speed choice only, as in the shadow test: a
// window without it is widened to the whole line).
constexpr double kOwnWindowFraction = 1e-6;
// A shadow ray through transparent blockers is followed across at most this many surfaces;
// past them the light counts as blocked.
constexpr int kMaxShadowCrossings = 64;

// The boundary of `leaf` nearest t = 0 among r's spans within [-h, h], if nearer than h.
bool OwnCrossing(const CsgTree& tree, const Ray& r, uint32_t leaf, double h, TraceScratch& s,
                 double* t) {
  SpanList& l = s.spans;
  tree.Spans(r, h < kInf ? TRange{-h, h} : TRange{-kInf, kInf}, l, s.eval);
  double best = kInf;
  for (size_t k = 0; k < 2 * l.size(); ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (b.leaf == leaf && std::abs(b.t) < best) {
      best = std::abs(b.t);
      *t = b.t;
    }
  }
  return best < h;
}

}  // namespace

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

uint32_t FindVisibleHits(const CsgTree& tree, const PacketTracer& packets,
                         const simd::RayPacket& rays, uint32_t active, TraceScratch& s,
                         Boundary* hits) {
  s.primaryRays += static_cast<uint64_t>(std::popcount(active));
  uint32_t found = packets.FirstHit(rays, active, hits, s.eval, s.packets);
  if (tree.SurfaceCount() == 0) return found;
  for (uint32_t m = active; m; m &= m - 1) {
    const size_t i = static_cast<size_t>(std::countr_zero(m));
    const bool solid = found >> i & 1;
    double t;
    uint32_t leaf, face;
    if (tree.SurfaceHit(rays.RayAt(i), TRange{rays.tMin[i], solid ? hits[i].t : kInf}, &t, &leaf,
                        &face) &&
        (!solid || t < hits[i].t)) {
      hits[i] = Boundary{t, leaf, face, false};
      found |= 1u << i;
    }
  }
  return found;
}

bool FindVisibleHitFrom(const CsgTree& tree, const Ray& r, const Boundary& from, TraceScratch& s,
                        Boundary* hit) {
  if (!r.IsValid()) return false;
  const auto& leaves = tree.Leaves();
  const bool solid = from.leaf < leaves.size() && leaves[from.leaf].primitive->IsSolid();
  // The solids: past the own crossing t_c (the next double up, or 0 when rounding put it
  // behind the origin), the first visible boundary, read as a primary ray's.
  double start = 0;
  if (solid) {
    const Bounds3 b = tree.Bounds();
    const double scale = std::max(b.IsFinite() ? b.Scale() : 0.0, r.o.cwiseAbs().maxCoeff());
    double h = kOwnWindowFraction * scale / r.d.norm();
    if (!(h > 0) || !std::isfinite(h)) h = kInf;
    double tc = 0;
    bool own = OwnCrossing(tree, r, from.leaf, h, s, &tc);
    if (!own && h < kInf) own = OwnCrossing(tree, r, from.leaf, kInf, s, &tc);
    if (own && tc >= 0) start = std::nextafter(tc, kInf);
  }
  bool found = tree.FirstHit(r, TRange{start, kInf}, hit, s.eval);
  // The surfaces: a triangle is planar, so the own one is met at most once, at the origin.
  TRange window{0, found ? hit->t : kInf};
  double t;
  uint32_t leaf, face;
  for (int pass = 0; pass < 2; ++pass) {
    if (!tree.SurfaceHit(r, window, &t, &leaf, &face)) break;
    if (leaf == from.leaf) {
      window.min = t;  // the range is open: the own crossing is left out
      continue;
    }
    if (!found || t < hit->t) {
      *hit = Boundary{t, leaf, face, false};
      found = true;
    }
    break;
  }
  return found;
}

bool Refract(const Vec3& d, const Vec3& n, double n1, double n2, Vec3* t) {
  // t = eta d + (eta cos_i - cos_t) n, cos_t^2 = 1 - eta^2 (1 - cos_i^2).
  const double eta = n1 / n2;
  const double cosi = -d.dot(n);
  const double k = 1 - eta * eta * (1 - cosi * cosi);
  if (!(k >= 0)) return false;
  *t = (eta * d + (eta * cosi - std::sqrt(k)) * n).normalized();
  return true;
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

bool HasRecursiveMaterial(const Scene& scene) {
  for (const Material& m : scene.materials)
    if (!m.IsPattern() && (m.reflective.maxCoeff() > 0 || m.transparent.maxCoeff() > 0))
      return true;
  return false;
}

std::string UnusedRecursionWarning(const Scene& scene, bool bouncesGiven, bool weightGiven) {
  if (!(bouncesGiven || weightGiven) || HasRecursiveMaterial(scene)) return {};
  const char* what = bouncesGiven && weightGiven ? "--bounces and --weight change"
                     : bouncesGiven              ? "--bounces changes"
                                                 : "--weight changes";
  return std::string(what) +
         " nothing here: no material of the scene is reflective or transparent, so no "
         "reflected or refracted ray is traced";
}

Shader::Shader(const Scene& scene, const CsgTree& tree, bool shadows)
    : Shader(scene, tree, ShadeOptions{shadows, -1, -1}) {}

Shader::Shader(const Scene& scene, const CsgTree& tree, const ShadeOptions& options)
    : scene_(scene),
      tree_(tree),
      shadows_(options.shadows && !scene.lights.empty()),
      mit_(scene.format == "mit6837"),
      bounces_(options.bounces >= 0 ? options.bounces
               : mit_               ? kDefaultBouncesMit
                                    : kDefaultBounces),
      weight_(options.weight >= 0 ? options.weight
              : mit_              ? kDefaultWeightMit
                                  : kDefaultWeight),
      defaultDiffuse_(Material{}.diffuse) {
  for (const Material& m : scene.materials) {
    diffuse_.push_back(m.diffuse);
    if (!m.IsPattern() && m.transparent.maxCoeff() > 0) transparentBlockers_ = true;
  }
}

const Material& Shader::MaterialAt(int index) const {
  return index >= 0 && static_cast<size_t>(index) < scene_.materials.size()
             ? scene_.materials[index]
             : default_;
}

double Shader::IorOf(int medium) const {
  // A pattern medium refracts as its first material (the index does not vary per point).
  for (int guard = 0; guard < 64; ++guard) {
    const Material& m = MaterialAt(medium);
    if (!m.IsPattern()) return m.indexOfRefraction;
    medium = m.first;
  }
  return 1;
}

Vec3 Shader::Diffuse(const Boundary& hit) const {
  const int m = tree_.MaterialOf(hit);
  return m >= 0 && static_cast<size_t>(m) < diffuse_.size() ? diffuse_[m] : defaultDiffuse_;
}

namespace {

// The direction to a light, the t of the light along it, and the light's colour at p.
bool LightAt(const Light& light, const Vec3& p, Vec3* toLight, double* tLight, Vec3* radiance) {
  if (light.kind == Light::Kind::kPoint) {
    *toLight = light.position - p;  // unnormalized: the light is at t = 1
    *tLight = 1;
    const double r = toLight->norm();
    if (!(r > 0)) return false;
    const Vec3& a = light.attenuation;
    *radiance = light.color / (a.x() + a.y() * r + a.z() * r * r);
  } else {
    *toLight = -light.direction;
    *tLight = kInf;
    *radiance = light.color;
  }
  return true;
}

}  // namespace

Vec3 Shader::LightContribution(const Light& light, const Vec3& p, const Vec3& n, const Vec3& kd,
                               const Boundary& hit, TraceScratch& s) const {
  Vec3 toLight, radiance;
  double tLight;
  if (!LightAt(light, p, &toLight, &tLight, &radiance)) return Vec3::Zero();
  const double cosine = n.dot(toLight.normalized());
  if (!(cosine > 0)) return Vec3::Zero();  // facing away: no shadow ray needed
  if (shadows_ && TraceShadow(tree_, p, hit, toLight, tLight, s).blocked) return Vec3::Zero();
  return cosine * kd.cwiseProduct(radiance);
}

Vec3 Shader::ShadowFactor(const Vec3& p, const Boundary& own, const Vec3& toLight, double tLight,
                          TraceScratch& s) const {
  // The any-hit test first: most lit points have no blocker at all.
  if (!TraceShadow(tree_, p, own, toLight, tLight, s).blocked) return Vec3::Ones();
  return BlockedFactor(p, own, toLight, tLight, s);
}

Vec3 Shader::BlockedFactor(const Vec3& p, const Boundary& own, const Vec3& toLight, double tLight,
                           TraceScratch& s) const {
  if (mit_ || !transparentBlockers_) return Vec3::Zero();
  // Walk the blockers one by one, each leg starting exactly on the last one's surface.
  const bool point = tLight < kInf;
  const Vec3 light = p + toLight;
  Vec3 factor = Vec3::Ones();
  Ray ray{p, toLight};
  Boundary from = own;
  for (int i = 0; i < kMaxShadowCrossings; ++i) {
    ++s.shadowRays;
    Boundary b;
    if (!FindVisibleHitFrom(tree_, ray, from, s, &b) || !(b.t < (point ? 1.0 : kInf)))
      return factor;
    const Vec3 q = ray.At(b.t);
    const int m = tree_.MaterialOf(b);
    Vec3 kt = Vec3::Zero();
    if (MaterialAt(m).IsPattern()) {
      const MaterialMix mix = ResolveMaterial(scene_.materials, m, q);
      for (int k = 0; k < mix.count; ++k)
        kt += mix.weight[k] * scene_.materials[mix.index[k]].transparent;
    } else {
      kt = MaterialAt(m).transparent;
    }
    factor = factor.cwiseProduct(kt);
    if (!(factor.maxCoeff() > 0)) return Vec3::Zero();
    ray = Ray{q, point ? (light - q).eval() : toLight};
    from = b;
  }
  return Vec3::Zero();
}

Vec3 Shader::Shade(const Ray& r, const Boundary& hit, TraceScratch& s) const {
  return ShadeAt(r, hit, 0, 1.0, s);
}

Vec3 Shader::Trace(const Ray& r, double tmin, TraceScratch& s) const {
  Boundary hit;
  if (!FindVisibleHit(tree_, r, tmin, s, &hit)) return scene_.background;
  return Shade(r, hit, s);
}

Vec3 Shader::TraceFrom(const Ray& r, const Boundary& from, int depth, double weight,
                       TraceScratch& s) const {
  ++s.secondaryRays;
  Boundary hit;
  if (!FindVisibleHitFrom(tree_, r, from, s, &hit)) return scene_.background;
  return ShadeAt(r, hit, depth, weight, s);
}

Vec3 Shader::ShadeAt(const Ray& r, const Boundary& hit, int depth, double weight,
                     TraceScratch& s) const {
  const Vec3 p = r.At(hit.t);
  const Vec3 n = tree_.WorldNormal(r, hit);
  // A face seen from behind (a cut interior, the inner wall around a camera inside a solid, the
  // back of a triangle, the inside of a glass) is lit as the side the viewer sees; scenes that
  // ask for the MIT 6.837 convention (shadeBack off) show it black.
  if (n.dot(r.d) > 0 && !scene_.shadeBack) return Vec3::Zero();
  return ShadeSurface(r, hit, p, n, depth, weight, s, nullptr);
}

Vec3 Shader::ShadeSurface(const Ray& r, const Boundary& hit, const Vec3& p, const Vec3& n,
                          int depth, double weight, TraceScratch& s,
                          const KnownShadows* shadows) const {
  const int m = tree_.MaterialOf(hit);
  const Material& mat = MaterialAt(m);
  if (!mat.IsPattern()) return ShadePlain(mat, r, p, n, hit, depth, weight, s, shadows);
  // Shading is linear in the mix: each plain material lit (and its rays traced) on its own.
  const MaterialMix mix = ResolveMaterial(scene_.materials, m, p);
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < mix.count; ++k)
    c += mix.weight[k] * ShadePlain(scene_.materials[mix.index[k]], r, p, n, hit, depth,
                                    weight * mix.weight[k], s, shadows);
  return c;
}

void Shader::ShadePacket(const PacketTracer& packets, const Ray* rays, const Boundary* hits,
                         uint32_t found, size_t count, Vec3* out, TraceScratch& s) const {
  Vec3 p[kPacketLanes], n[kPacketLanes];
  uint32_t lit = 0;
  for (size_t i = 0; i < count; ++i) {
    if (!(found >> i & 1)) {
      p[i] = rays[i].o;  // a defined value for the lane's unused shadow rays
      n[i] = Vec3::UnitZ();
      continue;
    }
    p[i] = rays[i].At(hits[i].t);
    n[i] = tree_.WorldNormal(rays[i], hits[i]);
    if (n[i].dot(rays[i].d) > 0 && !scene_.shadeBack) {
      out[i] = Vec3::Zero();  // as ShadeAt: a back face the scene shows black
      continue;
    }
    lit |= 1u << i;
  }
  const size_t lights = scene_.lights.size();
  s.lightFactors.resize(kPacketLanes * lights);
  s.lightKnown.assign(kPacketLanes * lights, 0);
  if (shadows_) {
    // Per light, the shadow rays of the lit hits that face it (those ShadePlain traces for
    // every material), traced together.
    for (size_t l = 0; l < lights; ++l) {
      simd::RayPacket shadowRays;
      uint32_t own[kPacketLanes] = {};
      uint32_t wanted = 0;
      for (size_t i = 0; i < count; ++i) {
        Vec3 toLight = Vec3::UnitZ(), radiance;
        double tLight = 1;
        if (lit >> i & 1 && LightAt(scene_.lights[l], p[i], &toLight, &tLight, &radiance)) {
          const Vec3 towardsViewer = n[i].dot(rays[i].d) > 0 ? (-n[i]).eval() : n[i];
          if (towardsViewer.dot(toLight.normalized()) > 0) {
            wanted |= 1u << i;
            own[i] = hits[i].leaf;
          }
        }
        shadowRays.Add(Ray{p[i], toLight}, TRange{0, tLight});
      }
      if (!wanted) continue;
      s.shadowRays += static_cast<uint64_t>(std::popcount(wanted));
      uint32_t blocked = packets.Occluded(shadowRays, wanted, own, s.eval, s.packets);
      for (uint32_t m = tree_.SurfaceCount() > 0 ? wanted & ~blocked : 0; m; m &= m - 1) {
        const size_t i = static_cast<size_t>(std::countr_zero(m));
        if (tree_.SurfaceOccluded(shadowRays.RayAt(i), shadowRays.tMax[i], own[i]))
          blocked |= 1u << i;
      }
      for (uint32_t m = wanted; m; m &= m - 1) {
        const size_t i = static_cast<size_t>(std::countr_zero(m));
        const Ray ray = shadowRays.RayAt(i);
        s.lightFactors[i * lights + l] =
            blocked >> i & 1 ? BlockedFactor(p[i], hits[i], ray.d, shadowRays.tMax[i], s)
                             : Vec3::Ones();
        s.lightKnown[i * lights + l] = 1;
      }
    }
  }
  for (uint32_t m = lit; m; m &= m - 1) {
    const size_t i = static_cast<size_t>(std::countr_zero(m));
    const KnownShadows known{s.lightFactors.data() + i * lights, s.lightKnown.data() + i * lights};
    out[i] = ShadeSurface(rays[i], hits[i], p[i], n[i], 0, 1.0, s, &known);
  }
}

Vec3 Shader::ShadePlain(const Material& mat, const Ray& r, const Vec3& p, const Vec3& nOut,
                        const Boundary& hit, int depth, double weight, TraceScratch& s,
                        const KnownShadows* shadows) const {
  const bool back = nOut.dot(r.d) > 0;
  const Vec3 n = back ? (-nOut).eval() : nOut;  // towards the viewer
  const Vec3& kd = mat.diffuse;
  const Vec3& ks = mat.specular;
  // JSON's shininess 0 is no highlight; the course's exponent is used as given.
  const bool specular = ks.maxCoeff() > 0 && (mit_ || mat.shininess > 0);
  const Vec3 v = -r.d.normalized();

  // Local light: ambient, and per light the diffuse and the highlight.
  Vec3 c = scene_.ambient.cwiseProduct(kd);
  for (size_t index = 0; index < scene_.lights.size(); ++index) {
    const Light& light = scene_.lights[index];
    Vec3 toLight, radiance;
    double tLight;
    if (!LightAt(light, p, &toLight, &tLight, &radiance)) continue;
    const Vec3 l = toLight.normalized();
    const double cosine = n.dot(l);
    // The course's PhongMaterial::Shade adds the highlight for every light it is given,
    // ks L max(0, n.h)^e with no n.l test (only the diffuse is clamped at 0), so an MIT
    // scene keeps a highlight from a light behind the surface (the course's "weird lighting"
    // scenes show it). Other scenes light only the lit side.
    const bool highlightOnly = !(cosine > 0);
    if (highlightOnly && !(mit_ && specular)) continue;  // facing away: no shadow ray needed
    Vec3 lit = highlightOnly ? Vec3::Zero().eval() : (cosine * kd.cwiseProduct(radiance)).eval();
    if (specular) {
      const Vec3 h = (l + v).normalized();
      const double nh = std::max(0.0, n.dot(h));
      lit += std::pow(nh, mat.shininess) * ks.cwiseProduct(radiance);
    }
    if (shadows_) {
      const Vec3 f = shadows && shadows->known[index] ? shadows->factor[index]
                                                      : ShadowFactor(p, hit, toLight, tLight, s);
      if (!(f.maxCoeff() > 0)) continue;
      if (f != Vec3::Ones()) lit = lit.cwiseProduct(f);
    }
    c += lit;
  }

  // Secondary rays.
  if (depth >= bounces_) return c;
  Vec3 kr = mat.reflective, kt = mat.transparent;
  if (!(kr.maxCoeff() > 0) && !(kt.maxCoeff() > 0)) return c;
  const Vec3 d = r.d.normalized();
  const double cosi = -d.dot(n);  // > 0: n faces the incoming ray
  Vec3 refracted = Vec3::Zero();
  bool tir = false;
  if (kt.maxCoeff() > 0 || mat.fresnel) {
    double n1, n2;
    if (mit_) {
      // The course's rule: entering when the outward normal faces the ray.
      n1 = back ? mat.indexOfRefraction : 1.0;
      n2 = back ? 1.0 : mat.indexOfRefraction;
    } else {
      const auto& leaves = tree_.Leaves();
      const uint32_t own =
          hit.leaf < leaves.size() && leaves[hit.leaf].primitive->IsSolid() ? hit.leaf : kNoLeaf;
      n1 = IorOf(tree_.MediumAt(Ray{p, -d}, own, s.eval));
      n2 = IorOf(tree_.MediumAt(Ray{p, d}, own, s.eval));
    }
    tir = !Refract(d, n, n1, n2, &refracted);
    const double cost = tir ? 0.0 : -refracted.dot(n);
    if (mat.fresnel && !mit_) {
      // Schlick, with the cosine on the optically thinner side.
      const double r0 = ((n1 - n2) / (n1 + n2)) * ((n1 - n2) / (n1 + n2));
      const double c1 = 1 - (n1 > n2 ? cost : cosi);
      const double R = tir ? 1.0 : r0 + (1 - r0) * c1 * c1 * c1 * c1 * c1;
      kr *= R;
      kt *= 1 - R;
    }
    if (tir) {
      if (!mit_) kr += kt;  // the light that cannot leave is reflected
      kt = Vec3::Zero();
    }
  }
  // A ray's weight: the course multiplies it by the magnitude (length) of the reflective or
  // transparent colour ("weight * reflectiveColor.Length()" in its RayTracer::traceRay);
  // other scenes by the largest component, which POV-Ray's adc_bailout compares.
  auto strength = [&](const Vec3& k) { return mit_ ? k.norm() : k.maxCoeff(); };
  if (kr.maxCoeff() > 0) {
    const double w = weight * strength(kr);
    if (w >= weight_) {
      c += kr.cwiseProduct(TraceFrom(Ray{p, Reflect(d, n)}, hit, depth + 1, w, s));
    }
  }
  if (kt.maxCoeff() > 0) {
    const double w = weight * strength(kt);
    if (w >= weight_) c += kt.cwiseProduct(TraceFrom(Ray{p, refracted}, hit, depth + 1, w, s));
  }
  return c;
}

}  // namespace csgrt

#include "primitives/halfspace.h"

#include <sstream>
#include <stdexcept>
#include <string>

#include "primitives/tessellate.h"

namespace csgrt {

HalfSpace::HalfSpace(const Vec3& normal, double offset) : normal_(normal), offset_(offset) {
  if (!normal.allFinite() || normal.squaredNorm() == 0 || !std::isfinite(offset))
    throw std::invalid_argument(
        "halfspace: the normal must be finite and non-zero, the offset "
        "finite");
  bounds_ = Bounds3::Infinite();
  // An axis-aligned normal bounds one axis: n_i x_i <= offset. The quotient is rounded, so step
  // it one ulp outward to keep the bound conservative.
  for (int i = 0; i < 3; ++i) {
    if (normal[(i + 1) % 3] != 0 || normal[(i + 2) % 3] != 0) continue;
    const double x = offset / normal[i];
    if (!std::isfinite(x)) break;
    if (normal[i] > 0)
      bounds_.hi[i] = std::nextafter(x, kInf);
    else
      bounds_.lo[i] = std::nextafter(x, -kInf);
  }
}

void HalfSpace::Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const {
  out.clear();
  if (!r.IsValid()) return;
  // n.(o + t d) <= offset  <=>  t (n.d) <= offset - n.o.
  const double nd = normal_.dot(r.d);
  const double gap = offset_ - normal_.dot(r.o);
  Span s{Boundary{-kInf}, Boundary{kInf}};
  if (nd == 0) {
    if (!(gap > 0)) return;  // outside, or lying in the plane
  } else {
    // Error bound: gap within gamma(4) (|offset| + |n| |o|), nd within gamma(3) |n| |d|, the
    // quotient one more rounding; t moves by |n|_1 / |nd| per unit of origin error.
    const double t = gap / nd;
    const double n1 = normal_.cwiseAbs().sum();
    const double e = (Gamma(4) * (std::abs(offset_) + n1 * r.o.cwiseAbs().maxCoeff()) +
                      Gamma(4) * std::abs(t) * n1 * r.d.cwiseAbs().maxCoeff()) /
                         std::abs(nd) +
                     Gamma(2) * std::abs(t);
    const Boundary b{t, leaf, 0, false, false, SensitivityBits(n1 / std::abs(nd)), ErrBound(e)};
    if (nd > 0)
      s.out = b;  // leaving through the plane
    else
      s.in = b;  // entering through the plane
  }
  if (s.in.t < range.min) s.in = Boundary{range.min};
  if (s.out.t > range.max) s.out = Boundary{range.max};
  out.Append(s);
}

std::string HalfSpace::ToString() const {
  std::ostringstream s;
  s.precision(17);
  s << "halfspace{normal " << csgrt::ToString(normal_) << ", offset " << offset_ << "}";
  return s.str();
}

Tessellation HalfSpace::Tessellate(int, TessellationSide, const Bounds3& clip) const {
  Tessellation out;
  out.exact = true;
  if (clip.Empty() || !clip.IsFinite())
    throw std::invalid_argument("tessellate: a half-space needs a finite clip box");
  out.mesh = ClippedBox(clip.lo, clip.hi, normal_, offset_);
  if (out.mesh.triangles.size() < 4)
    throw std::invalid_argument("tessellate: " + ToString() + " does not meet the clip box " +
                                clip.ToString());
  // The cut points are rounded: measure how far any vertex is from the plane (the mesh is
  // convex, so its faces are no farther from the true polytope than its vertices).
  // Box corners are exact; every other vertex is a cut point meant to lie on the plane.
  const double nn = normal_.norm();
  for (const Vec3& v : out.mesh.vertices) {
    bool isCorner = true;
    for (int i = 0; i < 3; ++i) isCorner &= v[i] == clip.lo[i] || v[i] == clip.hi[i];
    if (!isCorner) out.deviation = std::max(out.deviation, std::abs(normal_.dot(v) - offset_) / nn);
  }
  return out;
}

}  // namespace csgrt

// The packet kernels, compiled once per Highway target (foreach_target re-includes this file).
// Each follows its scalar primitive line by line (primitives/sphere.cpp, box.cpp, cone.cpp): the
// same operations in the same order, branches turned into masks. The order of Eigen's sums is
// that of the default x86-64 build (SSE2, no -march); a build that changes it fails
// packet_spans_test rather than drifting silently.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "primitives/simd/packet_spans.cpp"
#include "primitives/simd/packet_spans.h"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cmath>

HWY_BEFORE_NAMESPACE();
namespace csgrt::simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// Eigen's sums of three terms (squaredNorm, dot, a row of a 3x3 product) associate to the left.
HWY_INLINE V Sum3(V a, V b, V c) { return hn::Add(hn::Add(a, b), c); }
HWY_INLINE V Dot3(V ax, V ay, V az, V bx, V by, V bz) {
  return Sum3(hn::Mul(ax, bx), hn::Mul(ay, by), hn::Mul(az, bz));
}
// Eigen's 3x3 matrix times vector computes rows 0 and 1 as one SSE2 packet,
// (m0 x + m1 y) + m2 z, and row 2 as the scalar tail, m0 x + (m1 y + m2 z).
HWY_INLINE V MatRow(const V (&m)[3][3], int row, V x, V y, V z) {
  if (row < 2) return Dot3(m[row][0], m[row][1], m[row][2], x, y, z);
  return hn::Add(hn::Mul(m[row][0], x), hn::Add(hn::Mul(m[row][1], y), hn::Mul(m[row][2], z)));
}
HWY_INLINE V MaxAbs3(V x, V y, V z) { return hn::Max(hn::Max(hn::Abs(x), hn::Abs(y)), hn::Abs(z)); }
HWY_INLINE M Finite(D d, V v) { return hn::Lt(hn::Abs(v), hn::Set(d, kInf)); }

// Lane bits of mask m for the vector at offset i of the packet.
HWY_INLINE uint32_t MaskBits(D d, M m, size_t i) {
  uint8_t bits[8] = {};
  hn::StoreMaskBits(d, m, bits);
  uint64_t word = 0;
  for (int k = 0; k < 8; ++k) word |= static_cast<uint64_t>(bits[k]) << (8 * k);
  return static_cast<uint32_t>(word << i);
}

void SphereSpans(const Sphere& sphere, const RayPacket& rays, PacketSpans& out) {
  const D d;
  const size_t n = hn::Lanes(d);
  const Vec3& center = sphere.center();
  const double radius = sphere.radius();
  const V cx = hn::Set(d, center.x()), cy = hn::Set(d, center.y()), cz = hn::Set(d, center.z());
  const V R = hn::Set(d, radius), RR = hn::Set(d, radius * radius);
  const V zero = hn::Zero(d);
  // Sphere::Spans's error-bound constants.
  const V sNum = hn::Set(d, 1.8 * radius), half = hn::Set(d, 0.5);
  const V g10 = hn::Set(d, Gamma(10)), g4 = hn::Set(d, Gamma(4));
  const V raise = hn::Set(d, 1 + 0x1p-21);
  const V cmax = hn::Set(d, center.cwiseAbs().maxCoeff());
  uint32_t hits = 0;
  for (size_t i = 0; i < rays.count; i += n) {
    const V ox = hn::Load(d, rays.ox + i), oy = hn::Load(d, rays.oy + i),
            oz = hn::Load(d, rays.oz + i);
    const V dx = hn::Load(d, rays.dx + i), dy = hn::Load(d, rays.dy + i),
            dz = hn::Load(d, rays.dz + i);
    // Sphere::Roots.
    const V fx = hn::Sub(ox, cx), fy = hn::Sub(oy, cy), fz = hn::Sub(oz, cz);
    const V a = Dot3(dx, dy, dz, dx, dy, dz);
    M ok = hn::And(hn::Gt(a, zero), Finite(d, a));
    const V bh = Dot3(fx, fy, fz, dx, dy, dz);
    const V k = hn::Div(bh, a);
    const V lx = hn::Sub(fx, hn::Mul(k, dx)), ly = hn::Sub(fy, hn::Mul(k, dy)),
            lz = hn::Sub(fz, hn::Mul(k, dz));
    const V ll = hn::Sqrt(Dot3(lx, ly, lz, lx, ly, lz));
    const V disc = hn::Mul(hn::Mul(a, hn::Sub(R, ll)), hn::Add(R, ll));
    ok = hn::And(ok, hn::Gt(disc, zero));
    const V c = hn::Sub(Dot3(fx, fy, fz, fx, fy, fz), RR);
    // A miss's lanes compute on (0 or NaN) and are masked out.
    const V q = hn::Neg(hn::Add(bh, hn::CopySign(hn::Sqrt(hn::Max(disc, zero)), bh)));
    const V x0 = hn::Div(q, a);
    const V x1 = hn::IfThenElse(hn::Ne(q, zero), hn::Div(c, q), hn::Neg(x0));
    const M swap = hn::Gt(x0, x1);
    const V t0 = hn::IfThenElse(swap, x1, x0), t1 = hn::IfThenElse(swap, x0, x1);
    ok = hn::And(ok, hn::Lt(t0, t1));
    // Sphere::Spans's bounds.
    const V S = hn::Div(sNum, hn::Mul(hn::Mul(half, a), hn::Sub(t1, t0)));
    const V p0 = hn::Add(hn::Add(MaxAbs3(ox, oy, oz), cmax), R);
    const V sg = hn::Mul(S, g10);
    const V A = hn::Mul(hn::Mul(sg, p0), raise);
    const V B = hn::Mul(hn::Add(g4, hn::Mul(sg, MaxAbs3(dx, dy, dz))), raise);
    hn::Store(t0, d, out.tIn + i);
    hn::Store(t1, d, out.tOut + i);
    hn::Store(hn::Add(A, hn::Mul(B, hn::Abs(t0))), d, out.errIn + i);
    hn::Store(hn::Add(A, hn::Mul(B, hn::Abs(t1))), d, out.errOut + i);
    hn::Store(S, d, out.sensIn + i);
    hn::Store(S, d, out.sensOut + i);
    hn::Store(zero, d, out.faceIn + i);
    hn::Store(zero, d, out.faceOut + i);
    hits |= MaskBits(d, ok, i);
  }
  out.hitMask = hits;
}

void BoxSpans(const Box& box, const RayPacket& rays, PacketSpans& out) {
  const D d;
  const size_t n = hn::Lanes(d);
  const V zero = hn::Zero(d), one = hn::Set(d, 1);
  const V inf = hn::Set(d, kInf), negInf = hn::Set(d, -kInf);
  const V g2 = hn::Set(d, Gamma(2)), raise = hn::Set(d, 1 + 0x1p-22);  // ErrBound(Gamma(2) |t|)
  const double* const origin[3] = {rays.ox, rays.oy, rays.oz};
  const double* const dir[3] = {rays.dx, rays.dy, rays.dz};
  uint32_t hits = 0;
  for (size_t i = 0; i < rays.count; i += n) {
    V o[3], dv[3];
    for (int axis = 0; axis < 3; ++axis) {
      o[axis] = hn::Load(d, origin[axis] + i);
      dv[axis] = hn::Load(d, dir[axis] + i);
    }
    // Ray::IsValid.
    M ok = hn::Gt(Dot3(dv[0], dv[1], dv[2], dv[0], dv[1], dv[2]), zero);
    for (int axis = 0; axis < 3; ++axis)
      ok = hn::And(ok, hn::And(Finite(d, o[axis]), Finite(d, dv[axis])));
    V tIn = negInf, tOut = inf, fIn = zero, fOut = zero, sIn = zero, sOut = zero;
    for (int axis = 0; axis < 3; ++axis) {
      const V lo = hn::Set(d, box.lo()[axis]), hi = hn::Set(d, box.hi()[axis]);
      const M parallel = hn::Eq(dv[axis], zero);
      // Parallel to this slab: inside only strictly between its planes.
      const M between = hn::And(hn::Gt(o[axis], lo), hn::Lt(o[axis], hi));
      ok = hn::And(ok, hn::Or(hn::Not(parallel), between));
      const M crossing = hn::Not(parallel);
      const V tLo = hn::Div(hn::Sub(lo, o[axis]), dv[axis]);
      const V tHi = hn::Div(hn::Sub(hi, o[axis]), dv[axis]);
      const V faceLo = hn::Set(d, 2 * axis), faceHi = hn::Set(d, 2 * axis + 1);
      const M swap = hn::Gt(tLo, tHi);
      const V near = hn::IfThenElse(swap, tHi, tLo), far = hn::IfThenElse(swap, tLo, tHi);
      const V fNear = hn::IfThenElse(swap, faceHi, faceLo),
              fFar = hn::IfThenElse(swap, faceLo, faceHi);
      const V sens = hn::Div(one, hn::Abs(dv[axis]));
      const M in = hn::And(crossing, hn::Gt(near, tIn));
      tIn = hn::IfThenElse(in, near, tIn);
      fIn = hn::IfThenElse(in, fNear, fIn);
      sIn = hn::IfThenElse(in, sens, sIn);
      const M outM = hn::And(crossing, hn::Lt(far, tOut));
      tOut = hn::IfThenElse(outM, far, tOut);
      fOut = hn::IfThenElse(outM, fFar, fOut);
      sOut = hn::IfThenElse(outM, sens, sOut);
    }
    ok = hn::And(ok, hn::Lt(tIn, tOut));
    hn::Store(tIn, d, out.tIn + i);
    hn::Store(tOut, d, out.tOut + i);
    hn::Store(hn::Mul(hn::Mul(g2, hn::Abs(tIn)), raise), d, out.errIn + i);
    hn::Store(hn::Mul(hn::Mul(g2, hn::Abs(tOut)), raise), d, out.errOut + i);
    hn::Store(sIn, d, out.sensIn + i);
    hn::Store(sOut, d, out.sensOut + i);
    hn::Store(fIn, d, out.faceIn + i);
    hn::Store(fOut, d, out.faceOut + i);
    hits |= MaskBits(d, ok, i);
  }
  out.hitMask = hits;
}

// a*b - c*e with one rounding (cone.cpp's DifferenceOfProducts): it needs a fused multiply-add,
// which targets without one (SSE4 and below) take from std::fma lane by lane.
HWY_INLINE V DifferenceOfProducts(D d, V a, V b, V c, V e) {
#if HWY_NATIVE_FMA
  (void)d;
  const V ce = hn::Mul(c, e);
  const V err = hn::NegMulAdd(c, e, ce);  // fma(-c, e, ce)
  return hn::Add(hn::MulAdd(a, b, hn::Neg(ce)), err);
#else
  double la[8], lb[8], lc[8], le[8];
  hn::StoreU(a, d, la);
  hn::StoreU(b, d, lb);
  hn::StoreU(c, d, lc);
  hn::StoreU(e, d, le);
  for (size_t i = 0; i < hn::Lanes(d); ++i) {
    const double ce = lc[i] * le[i];
    const double err = std::fma(-lc[i], le[i], ce);
    la[i] = std::fma(la[i], lb[i], -ce) + err;
  }
  return hn::LoadU(d, la);
#endif
}

// Cone::Spans for a cone without an apex (cylinders, frusta), in its local frame.
void ConeSpans(const Cone& cone, const RayPacket& rays, PacketSpans& out) {
  const D d;
  const size_t n = hn::Lanes(d);
  const Mat3& f = cone.frame();
  const Vec3& base = cone.p0();
  const double h = cone.height(), kk = cone.slope();
  const V zero = hn::Zero(d), inf = hn::Set(d, kInf), negInf = hn::Set(d, -kInf),
          noFace = hn::Set(d, -1);
  const V height = hn::Set(d, h), midZ = hn::Set(d, 0.5 * h), k = hn::Set(d, kk),
          k2 = hn::Set(d, kk * kk), r0 = hn::Set(d, cone.r0());
  const V faceSide = hn::Set(d, Cone::kSide), faceCap0 = hn::Set(d, Cone::kCap0),
          faceCap1 = hn::Set(d, Cone::kCap1);
  // The error-bound constants of Cone::Spans.
  const V pConst = hn::Set(d, base.cwiseAbs().maxCoeff()), hConst = hn::Set(d, h),
          rMax = hn::Set(d, std::max(cone.r0(), cone.r1()));
  const V capNum = hn::Set(d, 1.8), sideNum = hn::Set(d, 3.1 * (1 + std::abs(kk)));
  const V g3 = hn::Set(d, Gamma(3)), g4 = hn::Set(d, Gamma(4)), g8 = hn::Set(d, Gamma(8)),
          g16 = hn::Set(d, Gamma(16)), raise = hn::Set(d, 1 + 0x1p-22);
  V m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = hn::Set(d, f(i, j));
  const V bx = hn::Set(d, base.x()), by = hn::Set(d, base.y()), bz = hn::Set(d, base.z());
  uint32_t hits = 0;
  for (size_t i = 0; i < rays.count; i += n) {
    const V rox = hn::Load(d, rays.ox + i), roy = hn::Load(d, rays.oy + i),
            roz = hn::Load(d, rays.oz + i);
    const V rdx = hn::Load(d, rays.dx + i), rdy = hn::Load(d, rays.dy + i),
            rdz = hn::Load(d, rays.dz + i);
    // Ray::IsValid.
    M ok = hn::Gt(Dot3(rdx, rdy, rdz, rdx, rdy, rdz), zero);
    for (const V& c : {rox, roy, roz, rdx, rdy, rdz}) ok = hn::And(ok, Finite(d, c));
    // Local: frame * (o - p0), and frame * d.
    const V px = hn::Sub(rox, bx), py = hn::Sub(roy, by), pz = hn::Sub(roz, bz);
    const V ox = MatRow(m, 0, px, py, pz), oy = MatRow(m, 1, px, py, pz),
            oz = MatRow(m, 2, px, py, pz);
    const V dx = MatRow(m, 0, rdx, rdy, rdz), dy = MatRow(m, 1, rdx, rdy, rdz),
            dz = MatRow(m, 2, rdx, rdy, rdz);
    // The slab between the cap planes.
    const M parallel = hn::Eq(dz, zero);
    ok = hn::And(ok, hn::Or(hn::Not(parallel), hn::And(hn::Gt(oz, zero), hn::Lt(oz, height))));
    const V t0 = hn::Div(hn::Sub(zero, oz), dz), t1 = hn::Div(hn::Sub(height, oz), dz);
    const M slabSwap = hn::Gt(t0, t1);
    const V slabInT = hn::IfThenElse(parallel, negInf, hn::IfThenElse(slabSwap, t1, t0));
    const V slabOutT = hn::IfThenElse(parallel, inf, hn::IfThenElse(slabSwap, t0, t1));
    const V slabInF =
        hn::IfThenElse(parallel, noFace, hn::IfThenElse(slabSwap, faceCap1, faceCap0));
    const V slabOutF =
        hn::IfThenElse(parallel, noFace, hn::IfThenElse(slabSwap, faceCap0, faceCap1));
    // The side, around the point of the line closest to the axis midpoint.
    const V dd = Dot3(dx, dy, dz, dx, dy, dz);
    const V shift = hn::Div(hn::Neg(Dot3(ox, oy, hn::Sub(oz, midZ), dx, dy, dz)), dd);
    const V sx = hn::Add(ox, hn::Mul(shift, dx)), sy = hn::Add(oy, hn::Mul(shift, dy)),
            sz = hn::Add(oz, hn::Mul(shift, dz));
    const V rho = hn::Add(r0, hn::Mul(k, sz));
    const V a = hn::Sub(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(hn::Mul(k2, dz), dz));
    const V bh = hn::Sub(hn::Add(hn::Mul(sx, dx), hn::Mul(sy, dy)), hn::Mul(hn::Mul(k, dz), rho));
    const V c = hn::Sub(hn::Add(hn::Mul(sx, sx), hn::Mul(sy, sy)), hn::Mul(rho, rho));
    const M axial = hn::And(hn::Eq(a, zero), hn::Eq(bh, zero));
    // Parallel to the axis: inside the side iff c < 0, over the whole line.
    ok = hn::And(ok, hn::Or(hn::Not(axial), hn::Lt(c, zero)));
    const V disc = DifferenceOfProducts(d, bh, bh, a, c);
    const M twoRoots = hn::And(hn::Not(axial), hn::Gt(disc, zero));
    const M apexRoot = hn::AndNot(twoRoots, hn::And(hn::Not(axial), hn::Lt(a, zero)));
    ok = hn::And(ok, hn::Or(axial, hn::Or(twoRoots, apexRoot)));
    const V sqrtDisc = hn::IfThenElseZero(twoRoots, hn::Sqrt(hn::Max(disc, zero)));
    const V q = hn::Neg(hn::Add(bh, hn::CopySign(sqrtDisc, bh)));
    const V q0 = hn::Div(q, a), q1 = hn::Div(c, q);
    const M rootSwap = hn::Gt(q0, q1);
    const V apexU = hn::Div(hn::Neg(bh), a);
    const V u0 = hn::IfThenElse(twoRoots, hn::IfThenElse(rootSwap, q1, q0), apexU);
    const V u1 = hn::IfThenElse(twoRoots, hn::IfThenElse(rootSwap, q0, q1), apexU);
    // Which half-lines: [u0, u1] when a >= 0; else one nappe's (see Cone::Spans).
    const M bounded = hn::Ge(a, zero);
    const M towardsWide = hn::Lt(hn::Mul(dz, k), zero);
    const M hasIn = hn::And(hn::Not(axial), hn::Or(bounded, hn::Not(towardsWide)));
    const M hasOut = hn::And(hn::Not(axial), hn::Or(bounded, towardsWide));
    const V sideInT =
        hn::IfThenElse(hasIn, hn::Add(shift, hn::IfThenElse(bounded, u0, u1)), negInf);
    const V sideOutT = hn::IfThenElse(hasOut, hn::Add(shift, hn::IfThenElse(bounded, u1, u0)), inf);
    const V sideInF = hn::IfThenElse(hasIn, faceSide, noFace);
    const V sideOutF = hn::IfThenElse(hasOut, faceSide, noFace);
    // Inside both; at an equal t the cap is taken.
    const M inSide = hn::Gt(sideInT, slabInT), outSide = hn::Lt(sideOutT, slabOutT);
    const V tIn = hn::IfThenElse(inSide, sideInT, slabInT);
    const V tOut = hn::IfThenElse(outSide, sideOutT, slabOutT);
    const V fIn = hn::IfThenElse(inSide, sideInF, slabInF);
    const V fOut = hn::IfThenElse(outSide, sideOutF, slabOutF);
    ok = hn::And(ok, hn::Lt(tIn, tOut));
    // Error bounds.
    const V P0 = hn::Add(hn::Add(hn::Add(MaxAbs3(rox, roy, roz), pConst), hConst), rMax);
    const V dm = MaxAbs3(rdx, rdy, rdz);
    const V capS = hn::Div(capNum, hn::Abs(dz));
    const V sideS = hn::Div(sideNum, sqrtDisc);
    auto bound = [&](V t, V face, V* err, V* sens) {
      const V at = hn::Abs(t);
      const V P = hn::Add(P0, hn::Mul(at, dm));
      const V capErr = hn::Mul(hn::Add(hn::Mul(g3, at), hn::Mul(hn::Mul(capS, g8), P)), raise);
      const V sS =
          hn::Mul(hn::Abs(hn::Add(rho, hn::Mul(hn::Mul(k, hn::Sub(t, shift)), dz))), sideS);
      const V sideErr = hn::Mul(hn::Add(hn::Mul(g4, at), hn::Mul(hn::Mul(sS, g16), P)), raise);
      const M isCap = hn::Gt(face, zero);
      const M isBoundedSide = hn::And(hn::Eq(face, faceSide), hn::Gt(sqrtDisc, zero));
      *err = hn::IfThenElse(isCap, capErr, hn::IfThenElseZero(isBoundedSide, sideErr));
      *sens = hn::IfThenElse(isCap, capS, hn::IfThenElseZero(isBoundedSide, sS));
    };
    V errIn, errOut, sensIn, sensOut;
    bound(tIn, fIn, &errIn, &sensIn);
    bound(tOut, fOut, &errOut, &sensOut);
    hn::Store(tIn, d, out.tIn + i);
    hn::Store(tOut, d, out.tOut + i);
    hn::Store(errIn, d, out.errIn + i);
    hn::Store(errOut, d, out.errOut + i);
    hn::Store(sensIn, d, out.sensIn + i);
    hn::Store(sensOut, d, out.sensOut + i);
    hn::Store(fIn, d, out.faceIn + i);
    hn::Store(fOut, d, out.faceOut + i);
    hits |= MaskBits(d, ok, i);
  }
  out.hitMask = hits;
}

// Bounds3::IntersectP (pad 0) on every lane: the same products, the same selects (a comparison
// with a NaN is false in both), the same widening factors.
uint32_t BoxHits(const Bounds3& box, const LaneRays& rays, const double* tLo, const double* tHi,
                 uint32_t active, double* tEnter) {
  const D d;
  const size_t n = hn::Lanes(d);
  const V zero = hn::Zero(d);
  const V shrink = hn::Set(d, 1 - 2 * Gamma(3)), grow = hn::Set(d, 1 + 2 * Gamma(3));
  const double* const o[3] = {rays.ox, rays.oy, rays.oz};
  const double* const inv[3] = {rays.ix, rays.iy, rays.iz};
  uint32_t hits = 0;
  for (size_t i = 0; i < kPacketRays; i += n) {
    if (!((active >> i) & ((1u << n) - 1))) continue;
    V a = hn::LoadU(d, tLo + i), b = hn::LoadU(d, tHi + i);  // the callers' arrays: any alignment
    for (int k = 0; k < 3; ++k) {
      const V ok = hn::Load(d, o[k] + i), ik = hn::Load(d, inv[k] + i);
      const V lo = hn::Mul(hn::Sub(hn::Set(d, box.lo[k]), ok), ik);
      const V hi = hn::Mul(hn::Sub(hn::Set(d, box.hi[k]), ok), ik);
      const M swap = hn::Gt(lo, hi);
      V tNear = hn::IfThenElse(swap, hi, lo), tFar = hn::IfThenElse(swap, lo, hi);
      tNear = hn::Mul(tNear, hn::IfThenElse(hn::Gt(tNear, zero), shrink, grow));
      tFar = hn::Mul(tFar, hn::IfThenElse(hn::Gt(tFar, zero), grow, shrink));
      a = hn::IfThenElse(hn::Gt(tNear, a), tNear, a);
      b = hn::IfThenElse(hn::Lt(tFar, b), tFar, b);
    }
    if (tEnter) hn::StoreU(a, d, tEnter + i);
    hits |= MaskBits(d, hn::Not(hn::Gt(a, b)), i);
  }
  return hits & active;
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace csgrt::simd
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace csgrt::simd {

HWY_EXPORT(SphereSpans);
HWY_EXPORT(BoxSpans);
HWY_EXPORT(ConeSpans);
HWY_EXPORT(TargetName);
HWY_EXPORT(BoxHits);

uint32_t BoxHits(const Bounds3& box, const LaneRays& rays, const double* tLo, const double* tHi,
                 uint32_t active, double* tEnter) {
  return HWY_DYNAMIC_DISPATCH(BoxHits)(box, rays, tLo, tHi, active, tEnter);
}

void SphereSpans(const Sphere& sphere, const RayPacket& rays, PacketSpans& out) {
  HWY_DYNAMIC_DISPATCH(SphereSpans)(sphere, rays, out);
}
void BoxSpans(const Box& box, const RayPacket& rays, PacketSpans& out) {
  HWY_DYNAMIC_DISPATCH(BoxSpans)(box, rays, out);
}
bool ConeSpans(const Cone& cone, const RayPacket& rays, PacketSpans& out) {
  if (cone.hasApex()) return false;
  HWY_DYNAMIC_DISPATCH(ConeSpans)(cone, rays, out);
  return true;
}
const char* DispatchedTargetName() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

void PacketSpans::SpansAt(size_t i, const RayPacket& rays, uint32_t leaf, SpanList& out) const {
  out.clear();
  if (!((hitMask >> i) & 1)) return;
  auto end = [&](double t, double face, double err, double sens) {
    if (face < 0) return Boundary{t};  // an open end (no surface): no leaf, no bounds
    Boundary e{t, leaf, static_cast<uint32_t>(face)};
    e.sensitivity = SensitivityBits(sens);
    e.err = static_cast<float>(err);
    return e;
  };
  Span s{end(tIn[i], faceIn[i], errIn[i], sensIn[i]),
         end(tOut[i], faceOut[i], errOut[i], sensOut[i])};
  if (s.in.t < rays.tMin[i]) s.in = Boundary{rays.tMin[i]};
  if (s.out.t > rays.tMax[i]) s.out = Boundary{rays.tMax[i]};
  out.Append(s);
}

}  // namespace csgrt::simd
#endif  // HWY_ONCE

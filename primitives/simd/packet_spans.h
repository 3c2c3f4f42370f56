// Span tests of the common convex primitives on packets of rays, in SIMD through Google Highway:
// one binary holds the kernels for every x86 target Highway compiles (SSSE3, SSE4, AVX2,
// AVX-512, and the portable EMU128) and picks the best the CPU has at run time.
//
// Exactness: every lane runs the scalar primitive's arithmetic in the same order, in doubles
// (IEEE add, multiply, divide and square root are correctly rounded in every target, and nothing
// is contracted into FMA), so a lane's spans are bit for bit those of Primitive::Spans on the
// same ray: t, face, leaf, err and sensitivity (tests/primitives/packet_spans_test.cpp checks it
// on every target the machine runs).
#pragma once

#include <cstddef>
#include <cstdint>

#include "csg/base/math.h"
#include "csg/base/span.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/sphere.h"

namespace csgrt::simd {

// Rays per packet: two AVX-512 vectors of doubles, four of AVX2, eight of SSE.
inline constexpr size_t kPacketRays = 16;

// Up to kPacketRays rays and their t-windows, structure of arrays. Lanes past count are ignored
// (they keep whatever finite values they held, so the kernels never read garbage).
struct alignas(64) RayPacket {
  double ox[kPacketRays] = {}, oy[kPacketRays] = {}, oz[kPacketRays] = {};
  double dx[kPacketRays] = {}, dy[kPacketRays] = {}, dz[kPacketRays] = {};
  double tMin[kPacketRays] = {}, tMax[kPacketRays] = {};
  size_t count = 0;

  void Clear() { count = 0; }
  // Appends a ray (count < kPacketRays).
  void Add(const Ray& r, TRange range) {
    const size_t i = count++;
    ox[i] = r.o.x();
    oy[i] = r.o.y();
    oz[i] = r.o.z();
    dx[i] = r.d.x();
    dy[i] = r.d.y();
    dz[i] = r.d.z();
    tMin[i] = range.min;
    tMax[i] = range.max;
  }
  Ray RayAt(size_t i) const { return Ray{Vec3(ox[i], oy[i], oz[i]), Vec3(dx[i], dy[i], dz[i])}; }
  TRange RangeAt(size_t i) const { return TRange{tMin[i], tMax[i]}; }
};

// A convex primitive's answer per lane: at most one span. A face below 0 marks an open end
// (a cylinder's spans along its axis have none). The ends are kept unclipped, with
// their error bound (before the float conversion) and sensitivity (before the bfloat16
// conversion) in doubles; SpansAt applies the window and the conversions as the scalar code does.
struct alignas(64) PacketSpans {
  double tIn[kPacketRays], tOut[kPacketRays];
  double errIn[kPacketRays], errOut[kPacketRays];
  double sensIn[kPacketRays], sensOut[kPacketRays];
  double faceIn[kPacketRays], faceOut[kPacketRays];
  uint32_t hitMask = 0;  // bit i: lane i crosses the solid (before the window)

  // Lane i's spans, as Primitive::Spans(ray i, range i, leaf, out) gives them.
  void SpansAt(size_t i, const RayPacket& rays, uint32_t leaf, SpanList& out) const;
};

// The kernels, dispatched to the best target the CPU supports (or the one a test chose).
void SphereSpans(const Sphere& sphere, const RayPacket& rays, PacketSpans& out);
void BoxSpans(const Box& box, const RayPacket& rays, PacketSpans& out);
// Cylinders and frusta; false (out untouched) for a cone with an apex, which stays scalar.
bool ConeSpans(const Cone& cone, const RayPacket& rays, PacketSpans& out);

// Rays by lane (any lane may be unused) with their reciprocal directions: the slab tests'
// input. Unused lanes must hold numbers (any), not uninitialised memory.
struct alignas(64) LaneRays {
  double ox[kPacketRays] = {}, oy[kPacketRays] = {}, oz[kPacketRays] = {};
  double ix[kPacketRays] = {}, iy[kPacketRays] = {}, iz[kPacketRays] = {};
};
// Bit i set when lane i of active meets box within [tLo[i], tHi[i]]: Bounds3::IntersectP(ray i,
// its reciprocal direction, that range) with pad 0, bit for bit (the same products, selects and
// widening). tEnter (optional) receives each hit lane's entry t (IntersectP's t0). tLo and tHi
// must hold numbers in every lane.
uint32_t BoxHits(const Bounds3& box, const LaneRays& rays, const double* tLo, const double* tHi,
                 uint32_t active, double* tEnter = nullptr);

// The name of the target the dispatcher runs ("AVX3", "AVX2", "SSE4", ...).
const char* DispatchedTargetName();

}  // namespace csgrt::simd

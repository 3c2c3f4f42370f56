// The SIMD packet kernels against the scalar primitives, bit for bit, on every Highway target
// this machine can run (each test is instantiated once per target; Highway's dispatcher is
// pointed at it by SetSupportedTargetsForTest).
#include "primitives/simd/packet_spans.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "hwy/highway.h"
#include "hwy/tests/hwy_gtest.h"

namespace csgrt::simd {
namespace {

struct Case {
  Ray ray;
  TRange range;
};

// Rays of every kind a renderer sends and some it never does: aimed at the solid from near and
// far, starting inside, axis-parallel (zero direction components), tiny and huge directions,
// windows that clip either end, and invalid rays (zero or NaN direction).
std::vector<Case> RandomCases(const Vec3& centre, double size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> pick(0, 9);
  auto direction = [&] { return Vec3(gauss(rng), gauss(rng), gauss(rng)); };
  std::vector<Case> cases;
  for (int i = 0; i < 20000; ++i) {
    Ray r;
    const int kind = pick(rng);
    const double distance = size * (kind == 0 ? 1e6 : kind == 1 ? 0.3 : 4);
    r.o = centre + distance * direction().normalized();
    const Vec3 target = centre + 1.2 * size * Vec3(unit(rng), unit(rng), unit(rng));
    r.d = target - r.o;
    if (kind == 2) r.d = direction();
    if (kind == 3) r.d[rng() % 3] = 0;  // parallel to a slab
    if (kind == 4) {                    // along an axis
      const int axis = static_cast<int>(rng() % 3);
      const double s = r.d[axis];
      r.d = Vec3::Zero();
      r.d[axis] = s;
    }
    if (kind == 5) r.d *= 1e-5;
    if (kind == 6) r.d *= 1e7;
    TRange range{0, kInf};
    switch (rng() % 5) {
      case 1:
        range = TRange{-kInf, kInf};
        break;
      case 2:
        range = TRange{0.5 + 0.1 * unit(rng), 0.8 + 0.2 * unit(rng)};
        break;
      case 3:
        range = TRange{-1e-6, 1 + unit(rng)};
        break;
      default:
        break;
    }
    cases.push_back({r, range});
  }
  cases.push_back({Ray{centre + Vec3(5 * size, 0, 0), Vec3::Zero()}, TRange{0, kInf}});
  cases.push_back({Ray{centre, Vec3(std::nan(""), 1, 0)}, TRange{0, kInf}});
  cases.push_back({Ray{Vec3(kInf, 0, 0), Vec3(1, 0, 0)}, TRange{0, kInf}});
  return cases;
}

// Every field of every boundary, floats by their bits.
std::string Mismatch(const SpanList& scalar, const SpanList& packet) {
  if (scalar.size() != packet.size())
    return "span count " + std::to_string(scalar.size()) + " vs " + std::to_string(packet.size());
  for (size_t k = 0; k < 2 * scalar.size(); ++k) {
    const Boundary &a = scalar.BoundaryAt(k), &b = packet.BoundaryAt(k);
    if (std::memcmp(&a.t, &b.t, sizeof a.t) != 0) return "t of end " + std::to_string(k);
    if (std::memcmp(&a.err, &b.err, sizeof a.err) != 0) return "err of end " + std::to_string(k);
    if (a.leaf != b.leaf || a.face != b.face || a.flipped != b.flipped ||
        a.coincident != b.coincident || a.sensitivity != b.sensitivity)
      return "leaf, face, flags or sensitivity of end " + std::to_string(k);
  }
  return "";
}

// Runs the cases through the packet kernel in packets of kPacketRays and compares each lane with
// the scalar Spans; returns how many rays had spans (so a test can see it is not vacuous).
template <class Prim, class Kernel>
size_t ExpectSameSpans(const Prim& prim, const std::vector<Case>& cases, Kernel kernel) {
  constexpr uint32_t kLeaf = 7;
  RayPacket packet;
  PacketSpans spans;
  SpanList scalar, lane;
  size_t withSpans = 0, failures = 0;
  for (size_t first = 0; first < cases.size(); first += kPacketRays) {
    packet.Clear();
    const size_t count = std::min(kPacketRays, cases.size() - first);
    for (size_t j = 0; j < count; ++j) packet.Add(cases[first + j].ray, cases[first + j].range);
    kernel(prim, packet, spans);
    for (size_t j = 0; j < count; ++j) {
      const Case& c = cases[first + j];
      prim.Spans(c.ray, c.range, kLeaf, scalar);
      spans.SpansAt(j, packet, kLeaf, lane);
      withSpans += !scalar.empty();
      const std::string why = Mismatch(scalar, lane);
      if (!why.empty() && ++failures <= 5)
        ADD_FAILURE() << prim.ToString() << ": ray " << ToString(c.ray.o) << " + t "
                      << ToString(c.ray.d) << " in [" << c.range.min << ", " << c.range.max
                      << "]: " << why << "\n  scalar " << scalar.ToString() << "\n  packet "
                      << lane.ToString();
    }
  }
  EXPECT_EQ(failures, 0u);
  return withSpans;
}

class PacketSpansTest : public hwy::TestWithParamTarget {};

TEST_P(PacketSpansTest, DispatchesToTheTargetUnderTest) {
  EXPECT_STREQ(DispatchedTargetName(), hwy::TargetName(GetParam()));
}

TEST_P(PacketSpansTest, SphereSpansEqualTheScalarOnes) {
  const Sphere spheres[] = {Sphere(Vec3(0, 0, 0), 1), Sphere(Vec3(0.3, -0.1, 0.2), 2.5),
                            Sphere(Vec3(1e3, -2e3, 5), 1e-2), Sphere(Vec3(1e-9, 0, 0), 1e-8)};
  uint64_t seed = 1;
  for (const Sphere& s : spheres) {
    const std::vector<Case> cases = RandomCases(s.center(), s.radius(), seed++);
    const size_t withSpans = ExpectSameSpans(s, cases, SphereSpans);
    EXPECT_GT(withSpans, cases.size() / 4) << s.ToString();
  }
}

TEST_P(PacketSpansTest, BoxSpansEqualTheScalarOnes) {
  const Box boxes[] = {Box(Vec3(-1, -1, -1), Vec3(1, 1, 1)), Box(Vec3(0, 0, 0), Vec3(3, 0.5, 1)),
                       Box(Vec3(1e3, -2e3, 5), Vec3(1e3 + 1e-2, -2e3 + 3e-2, 5.02)),
                       Box(Vec3(-1e-8, 0, 0), Vec3(1e-8, 2e-8, 1e-8))};
  uint64_t seed = 11;
  for (const Box& b : boxes) {
    const Vec3 centre = 0.5 * (b.lo() + b.hi());
    const double size = 0.5 * (b.hi() - b.lo()).maxCoeff();
    const std::vector<Case> cases = RandomCases(centre, size, seed++);
    const size_t withSpans = ExpectSameSpans(b, cases, BoxSpans);
    EXPECT_GT(withSpans, cases.size() / 8) << b.ToString();
  }
}

TEST_P(PacketSpansTest, CylinderAndFrustumSpansEqualTheScalarOnes) {
  const Cone cones[] = {Cylinder(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.8),
                        Cylinder(Vec3(0.2, -0.3, 0.1), Vec3(1.5, 2, -0.7), 0.3),
                        Cone(Vec3(0, 0, -1), Vec3(0, 0, 1), 1, 0.25),
                        Cone(Vec3(1e3, -2e3, 5), Vec3(1e3 + 1e-2, -2e3, 5.01), 2e-3, 5e-3),
                        Cylinder(Vec3(1, 0, 0), Vec3(-1, 0, 0), 1e-3)};
  uint64_t seed = 21;
  size_t total = 0, totalWithSpans = 0;
  for (const Cone& c : cones) {
    const Vec3 centre = 0.5 * (c.p0() + c.p1());
    const double size = std::max(c.height(), std::max(c.r0(), c.r1()));
    std::vector<Case> cases = RandomCases(centre, size, seed++);
    // Along the axis, inside and outside the side (the spans with open ends).
    const Vec3 axis = (c.p1() - c.p0()) / c.height();
    for (double offset : {0.0, 0.5, 0.999, 1.001, 2.0}) {
      Vec3 radial = axis.unitOrthogonal() * offset * std::min(c.r0(), c.r1());
      cases.push_back({Ray{c.p0() + radial - axis, axis}, TRange{-kInf, kInf}});
      cases.push_back({Ray{c.p0() + radial + 0.5 * c.height() * axis, -axis}, TRange{0, kInf}});
    }
    PacketSpans probe;
    ASSERT_TRUE(ConeSpans(c, RayPacket{}, probe)) << c.ToString();
    const size_t withSpans = ExpectSameSpans(
        c, cases, [](const Cone& p, const RayPacket& r, PacketSpans& o) { ConeSpans(p, r, o); });
    EXPECT_GT(withSpans, 0u) << c.ToString();
    total += cases.size();
    totalWithSpans += withSpans;
  }
  EXPECT_GT(totalWithSpans, total / 16);
}

TEST_P(PacketSpansTest, ConesWithAnApexStayScalar) {
  PacketSpans out;
  EXPECT_FALSE(ConeSpans(Cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 0), RayPacket{}, out));
  EXPECT_TRUE(ConeSpans(Cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 0.5), RayPacket{}, out));
}

// Face-parallel rays exactly on a face plane and through an edge: the regularized cases.
TEST_P(PacketSpansTest, BoxDegenerateRaysEqualTheScalarOnes) {
  const Box b(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  std::vector<Case> cases;
  for (double y : {-1.0, -0.5, 1.0})
    for (double z : {-1.0, 0.0, 1.0})
      for (const Vec3& d : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(1, 1, 0), Vec3(1, -1, 1)})
        cases.push_back({Ray{Vec3(-3, y, z), d}, TRange{0, kInf}});
  ExpectSameSpans(b, cases, BoxSpans);
}

TEST_P(PacketSpansTest, BoxHitsEqualTheScalarSlabTest) {
  // The packet slab test against Bounds3::IntersectP lane by lane: the answer and the entry t,
  // on boxes from tiny to far, rays of every kind, partial masks.
  const Bounds3 boxes[] = {Bounds3(Vec3(-1, -1, -1), Vec3(1, 1, 1)),
                           Bounds3(Vec3(1e3, -2e3, 5), Vec3(1e3 + 1e-2, -2e3 + 2e-2, 5.01)),
                           Bounds3(Vec3(0, 0, 0), Vec3(0, 1, 1)),  // flat
                           Bounds3(Vec3(-kInf, -1, -1), Vec3(kInf, 1, 1))};
  uint64_t seed = 11;
  size_t hits = 0, failures = 0;
  for (const Bounds3& box : boxes) {
    const std::vector<Case> cases = RandomCases(Vec3(0, 0, 0), 2, seed++);
    for (size_t first = 0; first + kPacketRays <= cases.size(); first += kPacketRays) {
      LaneRays rays;
      double lo[kPacketRays], hi[kPacketRays], enter[kPacketRays];
      for (size_t i = 0; i < kPacketRays; ++i) {
        const Case& c = cases[first + i];
        const Vec3 inv = c.ray.d.cwiseInverse();
        rays.ox[i] = c.ray.o.x();
        rays.oy[i] = c.ray.o.y();
        rays.oz[i] = c.ray.o.z();
        rays.ix[i] = inv.x();
        rays.iy[i] = inv.y();
        rays.iz[i] = inv.z();
        lo[i] = c.range.min;
        hi[i] = c.range.max;
      }
      const uint32_t active = first % 3 == 0 ? 0xa5c3u : 0xffffu;
      const uint32_t got = BoxHits(box, rays, lo, hi, active, enter);
      for (size_t i = 0; i < kPacketRays; ++i) {
        const Case& c = cases[first + i];
        double t0 = 0, t1 = 0;
        const bool want =
            (active >> i & 1) && box.IntersectP(c.ray, c.ray.d.cwiseInverse(), c.range, &t0, &t1);
        hits += want;
        const bool same =
            want == ((got >> i & 1) != 0) && (!want || std::memcmp(&t0, &enter[i], sizeof t0) == 0);
        if (!same && ++failures <= 5)
          ADD_FAILURE() << box.ToString() << ": ray " << ToString(c.ray.o) << " + t "
                        << ToString(c.ray.d) << " lane " << i << " scalar " << want << " at " << t0
                        << ", packet " << (got >> i & 1) << " at " << enter[i];
      }
    }
  }
  EXPECT_EQ(failures, 0u);
  EXPECT_GT(hits, 10000u);
}

HWY_TARGET_INSTANTIATE_TEST_SUITE_P(PacketSpansTest);

}  // namespace
}  // namespace csgrt::simd

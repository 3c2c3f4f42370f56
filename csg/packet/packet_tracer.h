// The tree's first-hit and shadow queries on packets of up to simd::kPacketRays rays: one walk of
// the tree per packet instead of one per ray, the bounds tests of every lane at each node, and
// the span tests of spheres, boxes, cylinders and frusta in SIMD (primitives/simd). Each lane's
// spans are still merged by the scalar merges, in the scalar order: a lane's answer is the one
// CsgTree::FirstHit or CsgTree::Occluded gives for its ray, bit for bit
// (tests/csg/packet_tracer_test.cpp compares them). Where the packet walk would have to follow
// each lane on its own (a root group, a tree too tall for recursion, the window search of a
// difference with a BVH, many subtrahends on one ray, a lane the shadow window cannot decide),
// that lane takes the scalar path.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "csg/tree.h"
#include "primitives/simd/packet_spans.h"

namespace csgrt {

inline constexpr size_t kPacketLanes = simd::kPacketRays;

// One span list per lane.
using LaneSpans = std::array<SpanList, kPacketLanes>;

// Per-thread state of the packet queries: lane span lists handed out as a stack, reused across
// packets so the hot path stops allocating after warm-up.
class PacketScratch {
 public:
  LaneSpans& Push() {
    if (top_ == lists_.size()) lists_.emplace_back(std::make_unique<LaneSpans>());
    return *lists_[top_++];
  }
  void Pop(size_t n = 1) { top_ -= n; }

 private:
  friend class PacketTracer;
  // A BVH's candidates for the packet at one recursion depth: (child, mask of lanes).
  std::vector<std::pair<uint32_t, uint32_t>>& Candidates(size_t depth) {
    while (candidates_.size() <= depth) candidates_.emplace_back();
    return candidates_[depth];
  }
  std::vector<std::unique_ptr<LaneSpans>> lists_;
  // A deque: growing it while an outer level holds a reference must not move that one.
  std::deque<std::vector<std::pair<uint32_t, uint32_t>>> candidates_;
  size_t top_ = 0;
  std::vector<uint32_t> nearLanes_;  // a union's near operands' lanes (UnionOccluded)
  simd::RayPacket objectRays_;       // a leaf's active lanes in its object space
  simd::PacketSpans leafSpans_;
  SpanList tmp_;
};

class PacketTracer {
 public:
  explicit PacketTracer(const CsgTree& tree);

  // For each lane i set in active: hits[i] and bit i of the result are what
  // tree.FirstHit(rays.RayAt(i), rays.RangeAt(i), &hits[i], s) gives.
  uint32_t FirstHit(const simd::RayPacket& rays, uint32_t active, Boundary* hits, EvalScratch& s,
                    PacketScratch& ps) const;
  // For each lane i set in active, bit i of the result is
  // tree.Occluded(rays.RayAt(i), rays.tMax[i], ownLeaf[i], s): rays.tMax holds t_light (the
  // packet's tMin is not read).
  uint32_t Occluded(const simd::RayPacket& rays, uint32_t active, const uint32_t* ownLeaf,
                    EvalScratch& s, PacketScratch& ps) const;

 private:
  // The lanes' rays as the scalar code sees them, and their reciprocal directions.
  struct Lanes;
  // A t-window per lane (every lane holds a number: the SIMD slab tests read them all).
  struct Windows {
    double lo[kPacketLanes] = {}, hi[kPacketLanes] = {};
  };
  enum class LeafKind : uint8_t { kScalar, kSphere, kBox, kCone };

  // What is left of each lane's spans, [first in, last out]: the window of the next operand.
  static Windows Extents(const LaneSpans& l, uint32_t lanes);
  // The lanes of active whose rays meet box b within their windows; counts the visit and the
  // culled lanes as the scalar walk does.
  uint32_t Visit(const Bounds3& b, const Lanes& L, const Windows& w, uint32_t active,
                 EvalScratch& s) const;
  // Each lane's first span's in (the lanes with spans: the result).
  static uint32_t FirstIns(const LaneSpans& l, uint32_t lanes, Boundary* b);
  void EvalLeaf(uint32_t leaf, const Lanes& L, const Windows& w, uint32_t active, LaneSpans& out,
                EvalScratch& s, PacketScratch& ps) const;
  void Eval(int32_t node, const Lanes& L, const Windows& w, uint32_t active, LaneSpans& out,
            EvalScratch& s, PacketScratch& ps, size_t depth) const;
  void Subtract(int32_t node, const Lanes& L, uint32_t active, LaneSpans& out, EvalScratch& s,
                PacketScratch& ps, size_t depth) const;
  // Subtracts the subtrahends cand lists (child index, lanes), in order, one at a time.
  void SubtractEach(const std::vector<std::pair<uint32_t, uint32_t>>& cand, int32_t node,
                    const Lanes& L, uint32_t active, LaneSpans& out, EvalScratch& s,
                    PacketScratch& ps, size_t depth) const;
  // The BVH candidates of node n for the lanes, within windows w, ascending, into cand.
  void Candidates(const CsgTree::OpNode& n, const Lanes& L, const Windows& w, uint32_t active,
                  std::vector<std::pair<uint32_t, uint32_t>>& cand) const;
  uint32_t UnionFirstIn(const CsgTree::OpNode& n, const Lanes& L, const Windows& w, uint32_t active,
                        Boundary* b, EvalScratch& s, PacketScratch& ps, size_t depth) const;
  uint32_t DifferenceFirstIn(int32_t node, const Lanes& L, const Windows& w, uint32_t active,
                             Boundary* b, EvalScratch& s, PacketScratch& ps, size_t depth) const;
  uint32_t FirstIn(int32_t node, const Lanes& L, const Windows& w, uint32_t active, Boundary* b,
                   EvalScratch& s, PacketScratch& ps, size_t depth) const;
  // CsgTree::UnionOccluded for the lanes of active (shadow: their [-h, t_light]): adds the lanes
  // it finds blocked to *blocked, returns the lanes it cannot decide.
  uint32_t UnionOccluded(int32_t node, const Lanes& L, const Windows& shadow, const double* h,
                         const uint32_t* ownLeaf, uint32_t active, uint32_t* blocked,
                         EvalScratch& s, PacketScratch& ps) const;

  const CsgTree& tree_;
  std::vector<LeafKind> leafKinds_;
};

}  // namespace csgrt

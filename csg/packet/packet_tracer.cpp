#include "csg/packet/packet_tracer.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "csg/tree_rules.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/sphere.h"

// Each function below mirrors the scalar one of the same name (tree_evaluate.cpp,
// tree_query.cpp) with a lane mask: the same children over the same windows in the same order,
// the same merges per lane, the same counters. A change to one must be made to the other;
// packet_tracer_test compares them on random rays.

namespace csgrt {

namespace {

template <class F>
void ForEachLane(uint32_t mask, F&& f) {
  while (mask) {
    f(static_cast<size_t>(std::countr_zero(mask)));
    mask &= mask - 1;
  }
}

uint32_t Count(uint32_t mask) { return static_cast<uint32_t>(std::popcount(mask)); }

uint32_t NonEmpty(const LaneSpans& l, uint32_t mask) {
  uint32_t m = 0;
  ForEachLane(mask, [&](size_t i) {
    if (!l[i].empty()) m |= 1u << i;
  });
  return m;
}

}  // namespace

struct PacketTracer::Lanes {
  Ray ray[kPacketLanes];
  Vec3 inv[kPacketLanes];
  simd::LaneRays soa;  // the same rays by component, for the SIMD slab tests
  TRange Range(const Windows& w, size_t i) const { return TRange{w.lo[i], w.hi[i]}; }
  void Set(size_t i, const Ray& r) {
    ray[i] = r;
    inv[i] = r.d.cwiseInverse();
    soa.ox[i] = r.o.x();
    soa.oy[i] = r.o.y();
    soa.oz[i] = r.o.z();
    soa.ix[i] = inv[i].x();
    soa.iy[i] = inv[i].y();
    soa.iz[i] = inv[i].z();
  }
};

PacketTracer::PacketTracer(const CsgTree& tree) : tree_(tree) {
  leafKinds_.reserve(tree.leaves_.size());
  for (const CompiledLeaf& l : tree.leaves_) {
    const Primitive* p = l.primitive.get();
    LeafKind k = LeafKind::kScalar;
    if (dynamic_cast<const Sphere*>(p))
      k = LeafKind::kSphere;
    else if (dynamic_cast<const Box*>(p))
      k = LeafKind::kBox;
    else if (const auto* c = dynamic_cast<const Cone*>(p); c && !c->hasApex())
      k = LeafKind::kCone;
    leafKinds_.push_back(k);
  }
}

PacketTracer::Windows PacketTracer::Extents(const LaneSpans& l, uint32_t lanes) {
  Windows w;
  ForEachLane(lanes, [&](size_t i) {
    w.lo[i] = l[i].front().in.t;
    w.hi[i] = l[i].back().out.t;
  });
  return w;
}

uint32_t PacketTracer::Visit(const Bounds3& b, const Lanes& L, const Windows& w, uint32_t active,
                             EvalScratch& s) const {
  const uint32_t live = simd::BoxHits(b, L.soa, w.lo, w.hi, active);
  s.counters.nodesVisited += Count(active);
  s.counters.boundsCulled += Count(active & ~live);
  return live;
}

uint32_t PacketTracer::FirstIns(const LaneSpans& l, uint32_t lanes, Boundary* b) {
  uint32_t found = 0;
  ForEachLane(lanes, [&](size_t i) {
    if (l[i].empty()) return;
    b[i] = l[i].front().in;
    found |= 1u << i;
  });
  return found;
}

void PacketTracer::EvalLeaf(uint32_t leaf, const Lanes& L, const Windows& w, uint32_t active,
                            LaneSpans& out, EvalScratch& s, PacketScratch& ps) const {
  const CompiledLeaf& l = tree_.leaves_[leaf];
  const LeafKind kind = leafKinds_[leaf];
  if (kind == LeafKind::kScalar) {
    ForEachLane(active,
                [&](size_t i) { tree_.EvalLeaf(leaf, L.ray[i], L.Range(w, i), out[i], s); });
    return;
  }
  s.counters.primitiveTests += Count(active);
  simd::RayPacket& rays = ps.objectRays_;
  rays.Clear();
  size_t laneOf[kPacketLanes];
  ForEachLane(active, [&](size_t i) {
    laneOf[rays.count] = i;
    rays.Add(l.identity ? L.ray[i] : l.objectFromWorld.Apply(L.ray[i]), L.Range(w, i));
  });
  simd::PacketSpans& spans = ps.leafSpans_;
  switch (kind) {
    case LeafKind::kSphere:
      simd::SphereSpans(static_cast<const Sphere&>(*l.primitive), rays, spans);
      break;
    case LeafKind::kBox:
      simd::BoxSpans(static_cast<const Box&>(*l.primitive), rays, spans);
      break;
    case LeafKind::kCone:
      simd::ConeSpans(static_cast<const Cone&>(*l.primitive), rays, spans);
      break;
    case LeafKind::kScalar:
      break;
  }
  for (size_t k = 0; k < rays.count; ++k) {
    const size_t i = laneOf[k];
    spans.SpansAt(k, rays, leaf, out[i]);
    if (!l.identity) CsgTree::GrowByRayRounding(l, L.ray[i], out[i]);
  }
}

void PacketTracer::Eval(int32_t node, const Lanes& L, const Windows& w, uint32_t active,
                        LaneSpans& out, EvalScratch& s, PacketScratch& ps, size_t depth) const {
  const CsgTree::OpNode& n = tree_.nodes_[node];
  ForEachLane(active, [&](size_t i) { out[i].clear(); });
  const uint32_t live = Visit(n.bounds, L, w, active, s);
  if (!live) return;
  switch (n.kind) {
    case NodeKind::kPrimitive:
      EvalLeaf(n.leaf, L, w, live, out, s, ps);
      return;

    case NodeKind::kUnion:
    case NodeKind::kGroup: {
      // The candidates (all children, or the BVH's per lane), each evaluated over the range for
      // its lanes, then each lane's non-empty lists united in candidate order.
      std::vector<std::pair<uint32_t, uint32_t>>& cand = ps.Candidates(depth);
      cand.clear();
      if (n.bvh)
        Candidates(n, L, w, live, cand);
      else
        for (uint32_t c = 0; c < n.children.size(); ++c) cand.emplace_back(c, live);
      const size_t m = cand.size();
      const size_t first = ps.top_;
      for (size_t c = 0; c < m; ++c)
        Eval(n.children[cand[c].first], L, w, cand[c].second, ps.Push(), s, ps, depth + 1);
      std::vector<const SpanList*>& ptrs = s.ListPtrs(depth);
      ForEachLane(live, [&](size_t i) {
        ptrs.clear();
        for (size_t c = 0; c < m; ++c)
          if (cand[c].second >> i & 1 && !(*ps.lists_[first + c])[i].empty())
            ptrs.push_back(&(*ps.lists_[first + c])[i]);
        UniteOperands(ptrs.data(), ptrs.size(), out[i], s);
      });
      ps.Pop(m);
      return;
    }

    case NodeKind::kIntersection: {
      Eval(n.children[0], L, w, live, out, s, ps, depth + 1);
      LaneSpans& child = ps.Push();
      uint32_t lanes = live;
      for (size_t c = 1; c < n.children.size(); ++c) {
        lanes = NonEmpty(out, lanes);
        if (!lanes) break;
        Eval(n.children[c], L, Extents(out, lanes), lanes, child, s, ps, depth + 1);
        ForEachLane(lanes, [&](size_t i) {
          Intersection(out[i], child[i], ps.tmp_);
          ++s.counters.merges;
          out[i] = ps.tmp_;
        });
      }
      ps.Pop();
      return;
    }

    case NodeKind::kDifference:
      Eval(n.children[0], L, w, live, out, s, ps, depth + 1);
      Subtract(node, L, live, out, s, ps, depth);
      return;
  }
}

void PacketTracer::Candidates(const CsgTree::OpNode& n, const Lanes& L, const Windows& w,
                              uint32_t active,
                              std::vector<std::pair<uint32_t, uint32_t>>& cand) const {
  n.bvh->TraverseLanes(
      active,
      [&](const Bounds3& box, uint32_t mask, double*) {
        return simd::BoxHits(box, L.soa, w.lo, w.hi, mask);
      },
      [&](uint32_t item, uint32_t mask) { cand.emplace_back(item, mask); });
  // Query's order: ascending, so the merges' tie rules see each lane's children in the same
  // order as the scalar path.
  std::sort(cand.begin(), cand.end());
}

void PacketTracer::Subtract(int32_t node, const Lanes& L, uint32_t active, LaneSpans& out,
                            EvalScratch& s, PacketScratch& ps, size_t depth) const {
  const CsgTree::OpNode& n = tree_.nodes_[node];
  const uint32_t lanes = NonEmpty(out, active);
  if (!lanes) return;
  std::vector<std::pair<uint32_t, uint32_t>>& cand = ps.Candidates(depth);
  cand.clear();
  uint32_t united = 0;  // lanes with more candidates than are subtracted one by one
  if (n.bvh) {
    Candidates(n, L, Extents(out, lanes), lanes, cand);
    for (auto& c : cand) ++c.first;  // the BVH indexes the subtrahends from 0
    uint32_t counts[kPacketLanes] = {};
    for (const auto& c : cand) ForEachLane(c.second, [&](size_t i) { ++counts[i]; });
    ForEachLane(lanes, [&](size_t i) {
      if (counts[i] > CsgTree::kSequentialSubtrahends) united |= 1u << i;
    });
  } else {
    if (n.children.size() - 1 > CsgTree::kSequentialSubtrahends) united = lanes;
    for (uint32_t c = 1; c < n.children.size(); ++c) cand.emplace_back(c, lanes);
  }
  // Those lanes unite their subtrahends first: the scalar path.
  ForEachLane(united, [&](size_t i) {
    s.invDir = L.inv[i];
    tree_.Subtract(n, L.ray[i], out[i], s, depth);
  });
  if (lanes & ~united) SubtractEach(cand, node, L, lanes & ~united, out, s, ps, depth);
}

void PacketTracer::SubtractEach(const std::vector<std::pair<uint32_t, uint32_t>>& cand,
                                int32_t node, const Lanes& L, uint32_t active, LaneSpans& out,
                                EvalScratch& s, PacketScratch& ps, size_t depth) const {
  const CsgTree::OpNode& n = tree_.nodes_[node];
  LaneSpans& child = ps.Push();
  uint32_t lanes = active;
  for (const auto& [c, mask] : cand) {
    // Subtrahends only inside what is left of the minuend.
    lanes = NonEmpty(out, lanes);
    const uint32_t these = lanes & mask;
    if (!these) continue;
    Eval(n.children[c], L, Extents(out, these), these, child, s, ps, depth + 1);
    ForEachLane(these, [&](size_t i) {
      if (child[i].empty()) return;
      Difference(out[i], child[i], ps.tmp_);
      ++s.counters.merges;
      out[i] = ps.tmp_;
    });
  }
  ps.Pop();
}

uint32_t PacketTracer::FirstIn(int32_t node, const Lanes& L, const Windows& w, uint32_t active,
                               Boundary* b, EvalScratch& s, PacketScratch& ps, size_t depth) const {
  const CsgTree::OpNode& n = tree_.nodes_[node];
  uint32_t found = 0;
  if (n.bvh && CsgTree::UnionLike(n.kind)) return UnionFirstIn(n, L, w, active, b, s, ps, depth);
  if (n.bvh && n.kind == NodeKind::kDifference)
    return DifferenceFirstIn(node, L, w, active, b, s, ps, depth);
  switch (n.kind) {
    case NodeKind::kPrimitive: {
      const uint32_t live = Visit(n.bounds, L, w, active, s);
      if (!live) return 0;
      LaneSpans& l = ps.Push();
      EvalLeaf(n.leaf, L, w, live, l, s, ps);
      found = FirstIns(l, live, b);
      ps.Pop();
      return found;
    }

    case NodeKind::kUnion:
    case NodeKind::kGroup: {
      const uint32_t live = Visit(n.bounds, L, w, active, s);
      Windows window = w;
      uint32_t open = live;
      Boundary cb[kPacketLanes];
      for (size_t c = 0; c < n.children.size() && open; ++c) {
        const uint32_t f = FirstIn(n.children[c], L, window, open, cb, s, ps, depth + 1);
        ForEachLane(f, [&](size_t i) {
          if ((found >> i & 1) && !(cb[i].t < b[i].t)) return;
          b[i] = cb[i];
          found |= 1u << i;
          window.hi[i] = cb[i].t;
          if (window.hi[i] <= w.lo[i]) open &= ~(1u << i);  // nothing can come before the start
        });
      }
      return found;
    }

    case NodeKind::kIntersection: {
      LaneSpans& l = ps.Push();
      Eval(node, L, w, active, l, s, ps, depth);
      found = FirstIns(l, active, b);
      ps.Pop();
      return found;
    }

    case NodeKind::kDifference: {
      // Without a BVH the scalar code subtracts within one window, the whole range.
      const uint32_t live = Visit(n.bounds, L, w, active, s);
      if (!live) return 0;
      LaneSpans& minuend = ps.Push();
      LaneSpans& out = ps.Push();
      Eval(n.children[0], L, w, live, minuend, s, ps, depth + 1);
      const uint32_t lanes = NonEmpty(minuend, live);
      ForEachLane(lanes, [&](size_t i) {
        out[i] = minuend[i];
        out[i].Clip(L.Range(w, i));
      });
      Subtract(node, L, lanes, out, s, ps, depth);
      found = FirstIns(out, lanes, b);
      ps.Pop(2);
      return found;
    }
  }
  return found;
}

uint32_t PacketTracer::UnionFirstIn(const CsgTree::OpNode& n, const Lanes& L, const Windows& w,
                                    uint32_t active, Boundary* b, EvalScratch& s, PacketScratch& ps,
                                    size_t depth) const {
  const uint32_t live = Visit(n.bounds, L, w, active, s);
  // Each lane keeps its earliest first in; on a tie the child first in the children's order.
  // Each child is read up to the lane's best hit so far, included (the next double up): the
  // order of the visits changes the work, not the answer.
  uint32_t found = 0;
  uint32_t best[kPacketLanes];
  Windows window = w;
  Boundary cb[kPacketLanes];
  auto hits = [&](const Bounds3& box, uint32_t mask, double* t) {
    double enter[kPacketLanes];
    const uint32_t m = simd::BoxHits(box, L.soa, window.lo, window.hi, mask, enter);
    if (m) *t = enter[std::countr_zero(m)];
    return m;
  };
  n.bvh->TraverseLanes(live, hits, [&](uint32_t c, uint32_t mask) {
    const uint32_t f = FirstIn(n.children[c], L, window, mask, cb, s, ps, depth + 1);
    ForEachLane(f, [&](size_t i) {
      if ((found >> i & 1) && !(cb[i].t < b[i].t || (cb[i].t == b[i].t && c < best[i]))) return;
      b[i] = cb[i];
      best[i] = c;
      found |= 1u << i;
      window.hi[i] = std::nextafter(cb[i].t, kInf);
    });
  });
  return found;
}

uint32_t PacketTracer::DifferenceFirstIn(int32_t node, const Lanes& L, const Windows& w,
                                         uint32_t active, Boundary* b, EvalScratch& s,
                                         PacketScratch& ps, size_t depth) const {
  // The scalar FirstIn's windows, lane by lane in lockstep: each lane subtracts within a window
  // from its minuend's entry, widened fourfold until it holds a hit.
  const CsgTree::OpNode& n = tree_.nodes_[node];
  const uint32_t live = Visit(n.bounds, L, w, active, s);
  if (!live) return 0;
  LaneSpans& minuend = ps.Push();
  LaneSpans& out = ps.Push();
  Eval(n.children[0], L, w, live, minuend, s, ps, depth + 1);
  uint32_t open = NonEmpty(minuend, live), found = 0;
  double hi[kPacketLanes], step[kPacketLanes], start[kPacketLanes], end[kPacketLanes];
  ForEachLane(open, [&](size_t i) {
    const double lo = minuend[i].front().in.t;
    hi[i] = minuend[i].back().out.t;
    step[i] = (hi[i] - lo) * CsgTree::kFirstWindowFraction;
    if (!(step[i] > 0)) step[i] = kInf;  // an extent of a few subnormals: one window
    start[i] = w.lo[i];
    end[i] = lo;
  });
  while (open) {
    uint32_t last = 0;
    ForEachLane(open, [&](size_t i) {
      end[i] += step[i];
      if (!(end[i] < hi[i])) last |= 1u << i;
      out[i] = minuend[i];
      out[i].Clip(TRange{start[i], last >> i & 1 ? w.hi[i] : end[i]});
    });
    Subtract(node, L, open, out, s, ps, depth);
    ForEachLane(open, [&](size_t i) {
      const uint32_t bit = 1u << i;
      if (!out[i].empty()) {
        if (out[i].front().in.t == start[i] && start[i] > w.lo[i]) {
          // The result starts exactly where the window does: its real boundary there was
          // clipped away. Evaluate from the range's start instead (rare: a measure-zero t).
          out[i] = minuend[i];
          if (!(last & bit)) out[i].Clip(TRange{w.lo[i], end[i]});
          s.invDir = L.inv[i];
          tree_.Subtract(n, L.ray[i], out[i], s, depth);
        }
        b[i] = out[i].front().in;
        found |= bit;
        open &= ~bit;
        return;
      }
      if (last & bit) {
        open &= ~bit;
        return;
      }
      ++s.counters.windowRetries;
      start[i] = end[i];
      step[i] *= 4;
    });
  }
  ps.Pop(2);
  return found;
}

uint32_t PacketTracer::FirstHit(const simd::RayPacket& rays, uint32_t active, Boundary* hits,
                                EvalScratch& s, PacketScratch& ps) const {
  s.counters.rays += Count(active);
  s.counters.firstHitRays += Count(active);
  const int32_t root = tree_.root_;
  if (root < 0) return 0;
  Lanes L;
  Windows w;
  uint32_t lanes = 0;
  ForEachLane(active, [&](size_t i) {
    L.Set(i, rays.RayAt(i));
    w.lo[i] = rays.tMin[i];
    w.hi[i] = rays.tMax[i];
    const TRange range = L.Range(w, i);
    if (!L.ray[i].IsValid() || std::isnan(range.min) || std::isnan(range.max) || range.Empty())
      return;
    lanes |= 1u << i;
  });
  const CsgTree::OpNode& n = tree_.nodes_[root];
  uint32_t found = 0;
  if (n.kind == NodeKind::kGroup || n.height > CsgTree::kMaxRecursiveHeight) {
    ForEachLane(lanes, [&](size_t i) {
      s.invDir = L.inv[i];
      const bool hit = n.kind == NodeKind::kGroup
                           ? tree_.GroupFirstHit(L.ray[i], L.Range(w, i), &hits[i], s)
                           : tree_.VisibleIn(root, L.ray[i], L.Range(w, i), &hits[i], s, 0);
      if (hit) found |= 1u << i;
    });
    return found;
  }
  Boundary b[kPacketLanes];
  const uint32_t entered = FirstIn(root, L, w, lanes, b, s, ps, 0);
  uint32_t inside = 0;
  ForEachLane(entered, [&](size_t i) {
    if (b[i].IsSurface()) {
      hits[i] = b[i];
      found |= 1u << i;
    } else {
      inside |= 1u << i;
    }
  });
  if (inside) {
    // The ray starts inside the solid: the visible wall is the first span's out.
    LaneSpans& l = ps.Push();
    Eval(root, L, w, inside, l, s, ps, 0);
    ForEachLane(inside, [&](size_t i) {
      if (l[i].empty() || !l[i].front().out.IsSurface()) return;
      hits[i] = l[i].front().out;
      found |= 1u << i;
    });
    ps.Pop();
  }
  return found;
}

uint32_t PacketTracer::Occluded(const simd::RayPacket& rays, uint32_t active,
                                const uint32_t* ownLeaf, EvalScratch& s, PacketScratch& ps) const {
  s.counters.rays += Count(active);
  s.counters.occludedRays += Count(active);
  const int32_t root = tree_.root_;
  if (root < 0) return 0;
  Lanes L;
  Windows w;
  double h[kPacketLanes];
  uint32_t lanes = 0;
  ForEachLane(active, [&](size_t i) {
    L.Set(i, rays.RayAt(i));
    const double tLight = rays.tMax[i];
    if (!L.ray[i].IsValid() || !(tLight > 0)) return;
    h[i] = tree_.ShadowHalfWidth(L.ray[i]);
    w.lo[i] = -h[i];
    w.hi[i] = tLight;
    lanes |= 1u << i;
  });
  const CsgTree::OpNode& n = tree_.nodes_[root];
  uint32_t blocked = 0;
  // The lanes the packet cannot decide: the scalar rule from the start.
  auto scalar = [&](uint32_t mask) {
    ForEachLane(mask, [&](size_t i) {
      s.invDir = L.inv[i];
      const bool b =
          n.kind == NodeKind::kGroup
              ? tree_.GroupOccluded(L.ray[i], w.hi[i], ownLeaf[i], h[i], s, nullptr)
              : tree_.OccludedNode(root, L.ray[i], w.hi[i], ownLeaf[i], h[i], s, nullptr);
      if (b) blocked |= 1u << i;
    });
  };
  if (n.kind == NodeKind::kGroup || n.height > CsgTree::kMaxRecursiveHeight) {
    scalar(lanes);
    return blocked;
  }
  uint32_t windowed = 0;
  ForEachLane(lanes, [&](size_t i) {
    if (h[i] < kInf) windowed |= 1u << i;
  });
  scalar(lanes & ~windowed);
  uint32_t general = windowed;
  if (n.kind == NodeKind::kUnion) {
    uint32_t pastWindow = 0;
    ForEachLane(windowed, [&](size_t i) {
      if (h[i] < w.hi[i]) pastWindow |= 1u << i;
    });
    general &= ~pastWindow;
    general |= UnionOccluded(root, L, w, h, ownLeaf, pastWindow, &blocked, s, ps);
  }
  if (!general) return blocked;
  LaneSpans& l = ps.Push();
  Eval(root, L, w, general, l, s, ps, 0);
  uint32_t undecided = 0;
  ForEachLane(general, [&](size_t i) {
    bool decided = false;
    const size_t own = OwnByTag(l[i], ownLeaf[i], h[i], &decided);
    if (!decided)
      undecided |= 1u << i;
    else if (BlockedExcept(l[i], own, w.hi[i], nullptr))
      blocked |= 1u << i;
  });
  ps.Pop();
  scalar(undecided);
  return blocked;
}

uint32_t PacketTracer::UnionOccluded(int32_t node, const Lanes& L, const Windows& shadow,
                                     const double* h, const uint32_t* ownLeaf, uint32_t active,
                                     uint32_t* blocked, EvalScratch& s, PacketScratch& ps) const {
  if (!active) return 0;
  const CsgTree::OpNode& n = tree_.nodes_[node];
  const uint32_t live = Visit(n.bounds, L, shadow, active, s);
  if (!live) return 0;
  std::vector<std::pair<uint32_t, uint32_t>>& cand = ps.Candidates(0);
  cand.clear();
  if (n.bvh)
    Candidates(n, L, shadow, live, cand);
  else
    for (uint32_t c = 0; c < n.children.size(); ++c) cand.emplace_back(c, live);
  // The near operands per lane (boxes meeting [-h, h]) over the whole segment; each candidate
  // keeps the lanes for which it is far.
  Windows window;
  ForEachLane(live, [&](size_t i) {
    window.lo[i] = -h[i];
    window.hi[i] = h[i];
  });
  const size_t m = cand.size();
  std::vector<uint32_t>& nearOf = ps.nearLanes_;
  nearOf.clear();
  const size_t first = ps.top_;
  for (size_t c = 0; c < m; ++c) {
    const int32_t child = n.children[cand[c].first];
    const uint32_t nearLanes =
        simd::BoxHits(tree_.nodes_[child].bounds, L.soa, window.lo, window.hi, cand[c].second);
    cand[c].second &= ~nearLanes;
    if (!nearLanes) continue;
    nearOf.push_back(nearLanes);
    Eval(child, L, shadow, nearLanes, ps.Push(), s, ps, 1);
  }
  const size_t pushed = nearOf.size();
  LaneSpans& near = ps.Push();
  std::vector<const SpanList*>& ptrs = s.ListPtrs(0);
  uint32_t outside = 0, undecided = 0;
  ForEachLane(live, [&](size_t i) {
    ptrs.clear();
    for (size_t c = 0; c < pushed; ++c)
      if (nearOf[c] >> i & 1 && !(*ps.lists_[first + c])[i].empty())
        ptrs.push_back(&(*ps.lists_[first + c])[i]);
    SpanList& l = near[i];
    UniteOperands(ptrs.data(), ptrs.size(), l, s);
    bool decided = false;
    const size_t own = OwnByTag(l, ownLeaf[i], h[i], &decided);
    if (decided && BlockedExcept(l, own, h[i], nullptr))
      *blocked |= 1u << i;
    else if (!decided || !OutsideAt(l, h[i]))
      undecided |= 1u << i;
    else if (BlockedExcept(l, own, shadow.hi[i], nullptr))
      *blocked |= 1u << i;
    else
      outside |= 1u << i;
  });
  ps.Pop(pushed + 1);
  // Past the window, each lane stops at the first far operand crossing it (CrossesSurface).
  Windows past;
  ForEachLane(outside, [&](size_t i) {
    past.lo[i] = h[i];
    past.hi[i] = shadow.hi[i];
  });
  uint32_t pending = outside;
  for (size_t c = 0; c < m && pending; ++c) {
    const uint32_t lanes = cand[c].second & pending;
    if (!lanes) continue;
    LaneSpans& spans = ps.Push();
    Eval(n.children[cand[c].first], L, past, lanes, spans, s, ps, 1);
    ForEachLane(lanes, [&](size_t i) {
      for (size_t k = 0; k < 2 * spans[i].size(); ++k) {
        const Boundary& b = spans[i].BoundaryAt(k);
        if (b.IsSurface() && b.t > past.lo[i] && b.t < past.hi[i]) {
          pending &= ~(1u << i);
          *blocked |= 1u << i;
          return;
        }
      }
    });
    ps.Pop();
  }
  return undecided;
}

}  // namespace csgrt

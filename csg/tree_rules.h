// The parts of the shadow rule (CsgTree::Occluded) that the scalar and the packet queries
// (csg/packet/) share. Internal to csg/.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "csg/base/span.h"
#include "csg/tree.h"

namespace csgrt {

// Occluded first evaluates the shadow ray within t in [-h, tLight], h this fraction of the
// scene's scale along the ray. (A speed choice only: a window that does not hold the own
// crossing is widened to the whole line.)
inline constexpr double kShadowWindowFraction = 1e-6;

// The index among l's boundaries of the origin's crossing by its tag: ownLeaf's boundary nearest
// t = 0 (2 * l.size() when none). *decided: it is nearer than reach, so the nearest on the whole
// line when l holds [-reach, reach].
inline size_t OwnByTag(const SpanList& l, uint32_t ownLeaf, double reach, bool* decided) {
  const size_t nb = 2 * l.size();
  size_t own = nb;
  double dist = kInf;
  for (size_t k = 0; k < nb; ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (b.leaf == ownLeaf && std::abs(b.t) < dist) {
      dist = std::abs(b.t);
      own = k;
    }
  }
  *decided = dist < reach;
  return own;
}

// The index of the origin's crossing by its position: the boundary of l nearest tc, the own
// leaf's crossing on its own spans. Where the result is bounded there by another operand's
// coincident face (a union's operands with one top plane, a pocket's two cutters with one floor),
// the leaf's own boundary is merged away and that face's, within rounding of tc, stands for it.
// *decided: it is nearer to tc than lo, the low end of what l holds.
inline size_t OwnByPosition(const SpanList& l, double tc, double lo, bool* decided) {
  const size_t nb = 2 * l.size();
  size_t own = nb;
  double dist = kInf;
  for (size_t k = 0; k < nb; ++k) {
    const double d = std::abs(l.BoundaryAt(k).t - tc);
    if (d < dist) {
      dist = d;
      own = k;
    }
  }
  *decided = nb == 0 || dist < tc - lo;
  return own;
}

// Whether a surface boundary of l other than boundary own lies in (0, tLight).
inline bool BlockedExcept(const SpanList& l, size_t own, double tLight, Boundary* blocker) {
  for (size_t k = 0; k < 2 * l.size(); ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (k != own && b.IsSurface() && b.t > 0 && b.t < tLight) {
      if (blocker) *blocker = b;
      return true;
    }
  }
  return false;
}

// Whether t lies outside every span of l (a span's ends are inside).
inline bool OutsideAt(const SpanList& l, double t) {
  for (const Span& sp : l)
    if (sp.in.t <= t && t <= sp.out.t) return false;
  return true;
}

// out = the union of the n non-empty lists, as a union node merges its operands (one is
// copied, two merged, more swept at once), counting the merges.
inline void UniteOperands(const SpanList* const* lists, size_t n, SpanList& out, EvalScratch& s) {
  if (n == 0) {
    out.clear();
  } else if (n == 1) {
    out = *lists[0];
  } else if (n == 2) {
    Union(*lists[0], *lists[1], out);
    ++s.counters.merges;
  } else if (n > 2) {
    UnionAll(lists, n, out, s.Events());
    s.counters.merges += n - 1;
  }
}

}  // namespace csgrt

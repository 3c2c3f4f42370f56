#include "csg/base/span.h"

#include <algorithm>
#include <sstream>

namespace csgrt {

SpanList& SpanList::operator=(const SpanList& o) {
  if (this == &o) return *this;
  size_ = 0;
  reserve(o.size_);
  std::copy(o.begin(), o.end(), data());
  size_ = o.size_;
  return *this;
}

SpanList& SpanList::operator=(SpanList&& o) noexcept {
  if (this == &o) return *this;
  if (o.heap_) {
    heap_ = std::move(o.heap_);
    capacity_ = o.capacity_;
  } else {
    heap_.reset();
    capacity_ = kInline;
    std::copy(o.inline_, o.inline_ + o.size_, inline_);
  }
  size_ = o.size_;
  o.size_ = 0;
  o.capacity_ = kInline;
  return *this;
}

void SpanList::Grow(size_t n) {
  n = std::max(n, capacity_ * 2);
  std::unique_ptr<Span[]> h(new Span[n]);
  std::copy(begin(), end(), h.get());
  heap_ = std::move(h);
  capacity_ = n;
}

void SpanList::Append(const Boundary& in, const Boundary& out) {
  if (!(in.t < out.t)) return;  // zero-length or inverted (or NaN): regularized away
  if (size_ > 0 && !(back().out.t < in.t)) {
    // Touching or overlapping the previous span: fuse.
    if (out.t > back().out.t) back().out = out;
    return;
  }
  push_back(Span{in, out});
}

bool SpanList::ContainsT(double t) const {
  // Binary search for the first span whose out is beyond t.
  const Span* s =
      std::upper_bound(begin(), end(), t, [](double x, const Span& sp) { return x < sp.out.t; });
  return s != end() && s->in.t < t;
}

bool SpanList::IsValid() const {
  double prev = -kInf;
  for (size_t i = 0; i < size_; ++i) {
    const Span& s = data()[i];
    if (std::isnan(s.in.t) || std::isnan(s.out.t)) return false;
    if (!(s.in.t < s.out.t)) return false;
    if (i > 0 && !(prev < s.in.t)) return false;
    prev = s.out.t;
  }
  return true;
}

void SpanList::Clip(TRange range) {
  size_t w = 0;
  for (size_t i = 0; i < size_; ++i) {
    Span s = data()[i];
    if (s.in.t < range.min) s.in = Boundary{range.min};
    if (s.out.t > range.max) s.out = Boundary{range.max};
    if (s.in.t < s.out.t) data()[w++] = s;
  }
  size_ = w;
}

double SpanList::Length() const {
  double l = 0;
  for (const Span& s : *this) l += s.out.t - s.in.t;
  return l;
}

std::string SpanList::ToString() const {
  std::ostringstream o;
  o.precision(17);
  o << "{";
  for (size_t i = 0; i < size_; ++i) {
    const Span& s = data()[i];
    o << (i ? " " : "") << "[" << s.in.t << "(" << s.in.leaf << (s.in.flipped ? "'" : "") << "), "
      << s.out.t << "(" << s.out.leaf << (s.out.flipped ? "'" : "") << ")]";
  }
  o << "}";
  return o.str();
}

// ------------------------------------------------------------------------------------------------
// The merge and its tie policy (written here once).
//
// Each operand is a strictly increasing sequence of boundaries, alternately entering and leaving,
// so it changes state at most once at any t. The sweep visits every distinct t once, applies all
// the operands' changes at that t together, and only then compares the result's state before and
// after t. Hence:
//
//   equal endpoints, union:          A [=====]                 one span, no inner surface
//                                    B       [=====]     ->    [===========]
//   equal endpoints, intersection:   A [=====]
//                                    B       [=====]     ->    (nothing: a point vanishes)
//   coincident faces, difference:    A [===========]
//                                    B       [=====]     ->    [=====]      (A - B)
//                                    B [===========]     ->    (nothing: A - A is empty)
//   touching from outside:           A [=====]
//                                    B       [=====]     ->    A - B = A, unchanged
//
// Zero-length results therefore never arise and no epsilon is used: the algebra is exact on the
// floats it is given. Slivers from *different* floats for the same surface (a sphere and an
// equal sphere built another way, a cylinder on a translated cylinder) are the primitives'
// rounding; each end's error bound (Boundary::err) says how far that rounding can reach:
//   - union: a gap between two result spans whose ends lie on different leaves within the sum
//     of their bounds is fused (the exact solid may have none there);
//   - intersection and difference: a result span whose ends lie on different leaves within the
//     sum of their bounds is dropped (the exact solid may have none there).
// Under complement a gap becomes a span and back, so De Morgan and A - B = A n not B keep
// holding; the rule reads only the two ends, never which operand they came from. Where a span
// narrower than the bounds lies inside such a gap the result can depend on the order of the
// merges (fused first, it vanishes; merged first, its ends may not reach the other side).
//
// Which surface a result boundary carries when both operands change at the same t:
//   - the operand whose change alone would flip the result, A preferred when either would;
//   - when neither alone would (difference: A enters exactly where B leaves), A.
// So on coincident faces the first operand's surface (and material) wins, deterministically, and
// a difference shows the cutter's surface only where the cutter really bounds the result.
// ------------------------------------------------------------------------------------------------
namespace {

// Closes a result span: a union fuses it with the previous one across a gap within rounding;
// an intersection or a difference drops it when it is a sliver within rounding.
inline void Close(const Boundary& in, const Boundary& outEnd, bool fuseGaps, SpanList& out) {
  if (fuseGaps) {
    if (!out.empty() && WithinRounding(out.back().out, in)) {
      out.back().out = outEnd;
      return;
    }
  } else if (WithinRounding(in, outEnd)) {
    return;
  }
  out.push_back(Span{in, outEnd});
}

template <class Op>
void Merge(const SpanList& a, const SpanList& b, bool flipB, bool fuseGaps, Op op, SpanList& out) {
  out.clear();
  const size_t na = 2 * a.size(), nb = 2 * b.size();
  size_t ia = 0, ib = 0;
  bool inA = false, inB = false, inR = false;
  Boundary open;  // the pending entering boundary of the result
  while (ia < na || ib < nb) {
    double t;
    if (ia < na && ib < nb)
      t = std::min(a.BoundaryAt(ia).t, b.BoundaryAt(ib).t);
    else
      t = ia < na ? a.BoundaryAt(ia).t : b.BoundaryAt(ib).t;
    const bool changeA = ia < na && a.BoundaryAt(ia).t == t;
    const bool changeB = ib < nb && b.BoundaryAt(ib).t == t;
    const bool newA = changeA ? !inA : inA;
    const bool newB = changeB ? !inB : inB;
    const bool r = op(newA, newB);
    if (r != inR) {
      bool takeA;
      if (changeA && changeB)
        takeA = op(newA, inB) != inR || op(inA, newB) == inR;
      else
        takeA = changeA;
      Boundary bd = takeA ? a.BoundaryAt(ia) : b.BoundaryAt(ib);
      if (!takeA && flipB) bd.flipped = !bd.flipped;
      if (changeA && changeB) FoldTied(bd, takeA ? b.BoundaryAt(ib) : a.BoundaryAt(ia));
      if (r)
        open = bd;
      else
        Close(open, bd, fuseGaps, out);
      inR = r;
    }
    if (changeA) ++ia;
    if (changeB) ++ib;
    inA = newA;
    inB = newB;
  }
}

}  // namespace

void Union(const SpanList& a, const SpanList& b, SpanList& out) {
  if (a.empty()) {
    out = b;
    return;
  }
  if (b.empty()) {
    out = a;
    return;
  }
  Merge(
      a, b, false, true, [](bool x, bool y) { return x || y; }, out);
}

void Intersection(const SpanList& a, const SpanList& b, SpanList& out) {
  if (a.empty() || b.empty()) {
    out.clear();
    return;
  }
  Merge(
      a, b, false, false, [](bool x, bool y) { return x && y; }, out);
}

void Difference(const SpanList& a, const SpanList& b, SpanList& out) {
  if (a.empty() || b.empty()) {
    out = a;
    return;
  }
  Merge(
      a, b, true, false, [](bool x, bool y) { return x && !y; }, out);
}

void UnionAll(const SpanList* const* lists, size_t count, SpanList& out,
              std::vector<UnionEvent>& events) {
  out.clear();
  events.clear();
  for (size_t c = 0; c < count; ++c)
    for (const Span& s : *lists[c]) {
      events.push_back(UnionEvent{s.in.t, static_cast<uint32_t>(c), true, s.in});
      events.push_back(UnionEvent{s.out.t, static_cast<uint32_t>(c), false, s.out});
    }
  std::sort(events.begin(), events.end(), [](const UnionEvent& x, const UnionEvent& y) {
    return x.t < y.t || (x.t == y.t && x.child < y.child);
  });
  // Same policy as Merge: all changes at one t first, then compare the state. The boundary a
  // result change carries is the lowest-index child that changed in the same direction.
  size_t depth = 0;
  Boundary open;
  for (size_t i = 0; i < events.size();) {
    const double t = events[i].t;
    const size_t before = depth;
    const Boundary* firstIn = nullptr;
    const Boundary* firstOut = nullptr;
    const size_t tied = i;
    for (; i < events.size() && events[i].t == t; ++i) {
      if (events[i].entering) {
        ++depth;
        if (!firstIn) firstIn = &events[i].b;
      } else {
        --depth;
        if (!firstOut) firstOut = &events[i].b;
      }
    }
    // The ends at one t fold into the one taken, as in Merge (there only the two operands'
    // ends at t can be tied; here all the children's).
    if (before == 0 && depth > 0) {
      open = *firstIn;
      for (size_t k = tied; k < i; ++k)
        if (&events[k].b != firstIn) FoldTied(open, events[k].b);
    } else if (before > 0 && depth == 0) {
      Boundary close = *firstOut;
      for (size_t k = tied; k < i; ++k)
        if (&events[k].b != firstOut) FoldTied(close, events[k].b);
      Close(open, close, true, out);
    }
  }
}

void Complement(const SpanList& a, TRange range, SpanList& out) {
  out.clear();
  Boundary prev{range.min};
  for (const Span& s : a) {
    Boundary in = s.in, o = s.out;
    in.flipped = !in.flipped;
    o.flipped = !o.flipped;
    if (!in.IsSurface()) in = Boundary{in.t};
    if (!o.IsSurface()) o = Boundary{o.t};
    out.Append(prev, in);
    prev = o;
  }
  out.Append(prev, Boundary{range.max});
  // Spans of a that reach beyond range would otherwise leave complement pieces outside it.
  out.Clip(range);
}

}  // namespace csgrt

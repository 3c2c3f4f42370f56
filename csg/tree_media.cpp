#include <algorithm>
#include <cmath>

#include "csg/tree.h"

// The medium a ray travels in, read from the spans of the solids it starts on or in: which
// solids contain the points just past its origin. A refracted ray leaving a surface gets the
// index of refraction of what it enters from this, not from the side the normal faces, so a
// liquid inside a glass, or a bubble cut out of a glass, each bend the ray by their own ratio.

namespace csgrt {

namespace {

// The window first evaluated around the origin, as a fraction of the scene's scale along the
// ray (the same speed choice as the shadow test: a window that does not hold the own crossing
// is widened to the whole line).
constexpr double kMediaWindowFraction = 1e-6;

}  // namespace

int CsgTree::MediumAt(const Ray& r, uint32_t ownLeaf, EvalScratch& s) const {
  if (root_ < 0 || !r.IsValid()) return kNoMaterial;
  s.invDir = r.d.cwiseInverse();
  const OpNode& root = nodes_[root_];
  // The solids: a union's children, each evaluated on its own (the union's merge would fuse a
  // liquid and its glass where they touch); a tall tree is read as one solid, without recursion.
  bool perChild = root.kind == NodeKind::kUnion;
  if (perChild)
    for (int32_t c : root.children)
      if (nodes_[c].height > kMaxRecursiveHeight) perChild = false;
  const size_t objects = perChild ? root.children.size() : 1;

  const double scale = std::max(boundsScale_, r.o.cwiseAbs().maxCoeff());
  double h = kMediaWindowFraction * scale / r.d.norm();
  if (!(h > 0) || !std::isfinite(h)) h = kInf;

  SpanList& l = s.Push();
  int medium = kNoMaterial;
  while (true) {
    medium = kNoMaterial;
    bool ownSeen = false;
    size_t best = 0;  // the union's order decides between overlapping solids
    auto visit = [&](size_t o) {
      const TRange window{-h, h};
      if (perChild)
        Eval(root.children[o], r, window, l, s, 1);
      else
        EvalRoot(r, window, l, s);
      if (l.empty()) return;
      // The origin's crossing of the own surface is that leaf's boundary nearest t = 0, on
      // whichever side rounding put it: past it the ray is inside iff it is a span's in.
      size_t ownK = 2 * l.size();
      double ownDist = kInf;
      for (size_t k = 0; k < 2 * l.size(); ++k) {
        const Boundary& b = l.BoundaryAt(k);
        if (ownLeaf != kNoLeaf && b.leaf == ownLeaf && std::abs(b.t) < ownDist) {
          ownDist = std::abs(b.t);
          ownK = k;
        }
      }
      const Span* inside = nullptr;
      if (ownDist < h) {
        ownSeen = true;
        if ((ownK & 1) == 0) inside = &l[ownK >> 1];
      } else {
        // Not on this solid's surface: inside iff a span holds the origin.
        for (const Span& sp : l)
          if (sp.in.t <= 0 && sp.out.t > 0) inside = &sp;
      }
      if (inside && !inside->in.IsSurface() && !inside->out.IsSurface() && h < kInf) {
        // The window cut the span at both ends: its surfaces, for the material, from the
        // whole line.
        if (perChild)
          Eval(root.children[o], r, TRange{-kInf, kInf}, l, s, 1);
        else
          EvalRoot(r, TRange{-kInf, kInf}, l, s);
        inside = nullptr;
        for (const Span& sp : l)
          if (sp.in.t <= 0 && sp.out.t > 0) inside = &sp;
      }
      if (inside) {
        // The solid's material: its surface's where the span enters (its exit's when the span
        // starts at the window's end).
        const int m = MaterialOf(inside->in);
        if (o + 1 >= best) {
          medium = m != kNoMaterial ? m : MaterialOf(inside->out);
          best = o + 1;
        }
      }
    };
    // A union with a BVH visits only the children whose boxes the window touches.
    if (perChild && root.bvh && h < kInf) {
      TRange window{-h, h};
      root.bvh->Traverse(r, &window, [&](uint32_t i, double) {
        visit(i);
        return true;
      });
    } else {
      for (size_t o = 0; o < objects; ++o) visit(o);
    }
    if (ownSeen || ownLeaf == kNoLeaf || h == kInf) break;
    ++s.counters.windowRetries;
    h = kInf;
  }
  s.Pop();
  return medium;
}

}  // namespace csgrt

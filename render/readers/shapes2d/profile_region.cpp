#include "render/readers/shapes2d/profile_region.h"

#include <Eigen/SVD>
#include <polyclipping/clipper.hpp>

#include "primitives/profile/profile_rings.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace csgrt {

namespace {

namespace cl = ClipperLib;

// Coordinates are scaled so the largest is about 2^40 grid units: far inside Clipper's integer
// range and the 53 bits its intersection arithmetic keeps.
constexpr int kGridBits = 40;

// Which polygon stands for each ellipse: the inscribed one (the region computed), or the one that
// shrinks or grows the result.
enum class Sense { kNominal, kInner, kOuter };

Sense Flip(Sense s) {
  return s == Sense::kInner ? Sense::kOuter : s == Sense::kOuter ? Sense::kInner : s;
}

struct Grid {
  double scale;  // grid units per profile unit
  int operations = 0;

  cl::IntPoint Point(const Vec2& v) const {
    return cl::IntPoint(cl::cInt(std::llround(v.x() * scale)),
                        cl::cInt(std::llround(v.y() * scale)));
  }
  Vec2 Back(const cl::IntPoint& p) const { return Vec2(double(p.X) / scale, double(p.Y) / scale); }
};

cl::Paths Execute(Grid& g, cl::ClipType type, const cl::Paths& subject, const cl::Paths& clip,
                  cl::PolyFillType fill) {
  cl::Clipper c;
  c.AddPaths(subject, cl::ptSubject, true);
  if (!clip.empty()) c.AddPaths(clip, cl::ptClip, true);
  cl::Paths out;
  c.Execute(type, out, fill, fill);
  ++g.operations;
  return out;
}

// The leaf's region: an ellipse's polygon, or a polygon's paths filled by the even-odd rule.
cl::Paths LeafPaths(const Profile2D& leaf, Sense sense, int sides, Grid& g, double* ellipseDev) {
  uint32_t first, count;
  leaf.LeafElements(0, &first, &count);
  cl::Paths paths;
  if (count == 0) return paths;
  if (leaf.Element(first).kind == ProfileElement::kEllipse) {
    const ProfileElement& e = leaf.Element(first);
    const double rho = sense == Sense::kOuter ? 1 / std::cos(kPi / sides) : 1.0;
    std::vector<Vec2> ring;
    const double h = AppendEllipseRing(e, sides, rho, &ring);
    // h is measured in the unit circle's frame: times the map's largest stretch.
    const double stretch = Eigen::JacobiSVD<Mat2>(e.m).singularValues()(0);
    *ellipseDev = std::max(*ellipseDev, h * stretch);
    cl::Path p;
    for (const Vec2& v : ring) p.push_back(g.Point(v));
    paths.push_back(std::move(p));
    return Execute(g, cl::ctUnion, paths, {}, cl::pftNonZero);
  }
  // A path is a chain of edges that returns to its first point.
  cl::Path path;
  Vec2 start = leaf.Element(first).a;
  for (uint32_t i = first; i < first + count; ++i) {
    const ProfileElement& e = leaf.Element(i);
    if (path.empty()) start = e.a;
    path.push_back(g.Point(e.a));
    if (e.b == start || i + 1 == first + count || leaf.Element(i + 1).a != e.b) {
      paths.push_back(std::move(path));
      path.clear();
    }
  }
  return Execute(g, cl::ctUnion, paths, {}, cl::pftEvenOdd);
}

cl::Paths Evaluate(const Profile2D& p, Sense sense, int sides, Grid& g, double* ellipseDev) {
  const Profile2D::Op op = p.TopOp();
  if (op == Profile2D::Op::kLeaf) return LeafPaths(p, sense, sides, g, ellipseDev);
  const std::vector<Profile2D> operands = p.Operands();
  if (op == Profile2D::Op::kUnion) {
    cl::Paths all;
    for (const Profile2D& o : operands) {
      const cl::Paths part = Evaluate(o, sense, sides, g, ellipseDev);
      all.insert(all.end(), part.begin(), part.end());
    }
    return Execute(g, cl::ctUnion, all, {}, cl::pftNonZero);
  }
  if (op == Profile2D::Op::kIntersection) {
    cl::Paths acc = Evaluate(operands[0], sense, sides, g, ellipseDev);
    for (size_t i = 1; i < operands.size() && !acc.empty(); ++i)
      acc = Execute(g, cl::ctIntersection, acc, Evaluate(operands[i], sense, sides, g, ellipseDev),
                    cl::pftNonZero);
    return acc;
  }
  // A difference: the subtrahends shrink the result where they grow.
  cl::Paths minuend = Evaluate(operands[0], sense, sides, g, ellipseDev);
  cl::Paths cut;
  for (size_t i = 1; i < operands.size(); ++i) {
    const cl::Paths part = Evaluate(operands[i], Flip(sense), sides, g, ellipseDev);
    cut.insert(cut.end(), part.begin(), part.end());
  }
  if (minuend.empty() || cut.empty()) return minuend;
  return Execute(g, cl::ctDifference, minuend, cut, cl::pftNonZero);
}

// Whether `outer` lies within `inner` grown by `grow` grid units (round joins: the arcs are
// inscribed, so the grown set is inside the true offset and the test errs on the safe side).
bool WithinGrown(const cl::Paths& outer, const cl::Paths& inner, double grow, Grid& g) {
  cl::ClipperOffset offset;
  offset.ArcTolerance = std::max(0.25, 1e-3 * grow);
  offset.AddPaths(inner, cl::jtRound, cl::etClosedPolygon);
  cl::Paths grown;
  offset.Execute(grown, grow);
  return Execute(g, cl::ctDifference, outer, grown, cl::pftNonZero).empty();
}

}  // namespace

ProfileRegion ProfileRegionParts(const Profile2D& profile, int ellipseSides) {
  const Bounds2 b = profile.Bounds();
  if (b.Empty()) return {};
  const double reach = std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff());
  if (!std::isfinite(reach))
    throw std::invalid_argument("the profile's coordinates are not finite");
  int exponent = 0;
  std::frexp(std::max(reach, 1e-300), &exponent);
  Grid g{std::ldexp(1.0, kGridBits - exponent)};
  if (!std::isfinite(g.scale) || !(g.scale > 0))
    throw std::invalid_argument("the profile's coordinates are out of range");

  double ellipseDev = 0;
  const cl::Paths nominal = Evaluate(profile, Sense::kNominal, ellipseSides, g, &ellipseDev);
  // Every operation rounds the vertices it creates to the grid (within sqrt(2) / 2 units) and
  // Clipper may move an intersection by one more unit; the operations are counted along the way.
  ProfileRegion out;
  {
    cl::Clipper c;
    c.StrictlySimple(true);
    c.AddPaths(nominal, cl::ptSubject, true);
    cl::PolyTree tree;
    c.Execute(cl::ctUnion, tree, cl::pftNonZero, cl::pftNonZero);
    ++g.operations;
    for (const cl::PolyNode* n = tree.GetFirst(); n; n = n->GetNext()) {
      if (n->IsHole()) continue;
      std::vector<std::vector<Vec2>> part;
      auto add = [&](const cl::Path& path) {
        std::vector<Vec2> ring;
        for (const cl::IntPoint& ip : path) ring.push_back(g.Back(ip));
        if (ring.size() >= 3) part.push_back(std::move(ring));
      };
      add(n->Contour);
      for (const cl::PolyNode* h : n->Childs) add(h->Contour);
      if (!part.empty()) out.parts.push_back(std::move(part));
    }
  }
  const double rounding = 2 * g.operations / g.scale;
  if (ellipseDev == 0) {
    out.deviation = rounding;
    return out;
  }
  Grid bracket{g.scale};
  double unused = 0;
  const cl::Paths inner = Evaluate(profile, Sense::kInner, ellipseSides, bracket, &unused);
  const cl::Paths outer = Evaluate(profile, Sense::kOuter, ellipseSides, bracket, &unused);
  if (outer.empty()) {
    out.deviation = rounding;
    return out;
  }
  if (inner.empty())
    throw std::invalid_argument("the region is too thin for its polygons' deviation to be bounded");
  // 4 units beyond delta absorb the grid's rounding of the three evaluations and the offset.
  const double slack = 4 + 2 * bracket.operations;
  for (double delta = ellipseDev; delta <= 4 * reach; delta *= 2) {
    if (WithinGrown(outer, inner, delta * g.scale + slack, bracket)) {
      out.deviation = delta + (slack + 2 * g.operations) / g.scale;
      return out;
    }
  }
  throw std::invalid_argument("no bound found for the deviation of the region's polygons");
}

namespace {

// The convex pieces of Clipper's strictly simple result: each outline with its holes triangulated.
void AppendConvexPieces(const cl::Paths& paths, const Grid& g,
                        std::vector<std::vector<Vec2>>* out) {
  cl::Clipper c;
  c.StrictlySimple(true);
  c.AddPaths(paths, cl::ptSubject, true);
  cl::PolyTree tree;
  c.Execute(cl::ctUnion, tree, cl::pftNonZero, cl::pftNonZero);
  for (const cl::PolyNode* n = tree.GetFirst(); n; n = n->GetNext()) {
    if (n->IsHole()) continue;
    std::vector<std::vector<Vec2>> rings;
    auto add = [&](const cl::Path& path) {
      std::vector<Vec2> ring;
      for (const cl::IntPoint& ip : path) ring.push_back(g.Back(ip));
      if (ring.size() >= 3) rings.push_back(std::move(ring));
    };
    add(n->Contour);
    if (rings.empty()) continue;
    for (const cl::PolyNode* h : n->Childs) add(h->Contour);
    ProfileRings triangulated;
    std::string why;
    if (!TriangulateRings(rings, &triangulated, &why, true))
      throw std::invalid_argument("a piece of the region: " + why);
    for (std::vector<Vec2>& piece : ConvexPieces(triangulated))
      if (piece.size() >= 3) out->push_back(std::move(piece));
  }
}

}  // namespace

SlabPieces SplitForSlabs(const std::vector<std::vector<Vec2>>& rings, double depth, double cell) {
  Bounds2 b;
  for (const auto& r : rings)
    for (const Vec2& v : r) b.Extend(v);
  SlabPieces out;
  if (b.Empty()) return out;
  const double reach = std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff());
  int exponent = 0;
  std::frexp(std::max(reach, 1e-300), &exponent);
  Grid g{std::ldexp(1.0, kGridBits - exponent)};
  cl::Paths paths;
  for (const auto& r : rings) {
    cl::Path p;
    for (const Vec2& v : r) p.push_back(g.Point(v));
    paths.push_back(std::move(p));
  }
  const cl::Paths region = Execute(g, cl::ctUnion, paths, {}, cl::pftEvenOdd);
  // Miter joins at the reflex corners stay farther than depth from them (a square cut beyond
  // the limit too): the core is inside the eroded region.
  cl::ClipperOffset offset;
  offset.AddPaths(region, cl::jtMiter, cl::etClosedPolygon);
  cl::Paths core;
  offset.Execute(core, -depth * g.scale);
  const cl::Paths strip =
      core.empty() ? region : Execute(g, cl::ctDifference, region, core, cl::pftNonZero);
  AppendConvexPieces(core, g, &out.core);
  const int nx = std::max(1, int(std::ceil((b.hi.x() - b.lo.x()) / cell)));
  const int ny = std::max(1, int(std::ceil((b.hi.y() - b.lo.y()) / cell)));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const Vec2 lo = b.lo + cell * Vec2(i, j);
      const Vec2 hi = i + 1 == nx && j + 1 == ny ? b.hi : lo + Vec2(cell, cell);
      const cl::Path square = {g.Point(lo), g.Point(Vec2(hi.x(), lo.y())), g.Point(hi),
                               g.Point(Vec2(lo.x(), hi.y()))};
      const cl::Paths piece = Execute(g, cl::ctIntersection, strip, {square}, cl::pftNonZero);
      if (!piece.empty()) AppendConvexPieces(piece, g, &out.strip);
    }
  // Each operation rounds the points it makes by at most sqrt(2) / 2 units and Clipper may move
  // an intersection by one more: as in ProfileRegionParts, two units per operation in a chain
  // (region, core or strip, cell, the pieces' union).
  out.rounding = 2 * 5 / g.scale;
  return out;
}

}  // namespace csgrt

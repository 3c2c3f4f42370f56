#include "render/readers/openscad_hull.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "csg/base/input_error.h"
#include "csg/reference/convex_decomposition.h"
#include "csg/reference/convex_hull.h"
#include "csg/reference/mesh_boolean.h"
#include "primitives/box.h"
#include "primitives/convex_support.h"
#include "primitives/linear_extrude.h"
#include "primitives/mesh.h"
#include "primitives/profile/profile_rings.h"
#include "primitives/rotate_extrude.h"
#include "primitives/tessellate.h"
#include "render/readers/scene_builder.h"
#include "render/readers/shapes2d/profile_region.h"

namespace csgrt {

namespace {

// The largest number of convex pieces a Minkowski sum of unions may expand into.
constexpr size_t kMaxSumPieces = 4096;
// The tessellation level for exact solids without a support function (20 * 4^4 triangles for
// round ones).
constexpr int kHullTessellationLevel = 4;
// The sides of an ellipse in a profile's boolean: as many as an extrusion's ellipse has at
// that level.
constexpr int kProfileEllipseSides = 8 << kHullTessellationLevel;

// One part of a child: a primitive under its transform, or (primitive null) a difference or
// intersection evaluated into a closed world-space mesh.
struct Part {
  std::shared_ptr<const Primitive> primitive;
  Transform worldFromObject;
  SourceLoc origin;
  PolyMesh mesh;
  // A deviation (object units) the primitive stands for beyond its own tessellation's: an
  // extrusion of one part of a profile's region computed as polygons.
  double extraDeviation = 0;
};

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The same extrusion of another profile.
std::shared_ptr<const Primitive> Reextruded(const Primitive& p, const Profile2D& profile) {
  if (const auto* le = dynamic_cast<const LinearExtrude*>(&p))
    return std::make_shared<LinearExtrude>(profile, le->height(), le->z0() != 0, le->scale(),
                                           le->twist());
  const auto& re = dynamic_cast<const RotateExtrude&>(p);
  // The profile as given (RotateExtrude keeps it mirrored to x >= 0), so the wedge starts where
  // the original's does.
  Mat2 flip = Mat2::Identity();
  flip(0, 0) = -1;
  return std::make_shared<RotateExtrude>(
      re.mirrored() ? profile.Transformed(flip, Vec2::Zero()) : profile, re.angle());
}

// Whether the extrusions' own tessellation takes the profile as one manifold mesh: one ellipse,
// or one polygon whose paths neither cross nor touch. Paths that only touch leave their rings in
// *touching (their mesh pinches where they touch, which a convex decomposition does not take).
bool TessellatedAsIs(const Profile2D& profile, ProfileRings* touching = nullptr) {
  if (profile.LeafCount() != 1) return false;
  if (profile.Element(0).kind == ProfileElement::kEllipse) return true;
  ProfileRings rings;
  std::string why;
  if (!PolygonProfileRings(profile, &rings, &why)) return false;
  if (!rings.touching) return true;
  if (touching) *touching = std::move(rings);
  return false;
}

// An extrusion whose profile its tessellation does not take (a 2-D boolean, a self-intersecting
// polygon) as extrusions of parts whose union is the solid: the union's operands (the extrusion
// of a union is the union of the extrusions), and for an operand that is a difference, an
// intersection or a self-intersecting polygon, the connected parts of its region computed as
// polygons (shapes2d/profile_region.h), carrying that computation's deviation. Anything else:
// the part itself.
std::vector<Part> ExtrusionParts(const Part& p) {
  const Profile2D* profile = nullptr;
  double sectionStretch = 1;  // the largest scale of a linear_extrude's cross-sections
  if (const auto* le = dynamic_cast<const LinearExtrude*>(p.primitive.get())) {
    profile = &le->profile();
    sectionStretch = std::max({1.0, le->scale().x(), le->scale().y()});
  } else if (const auto* re = dynamic_cast<const RotateExtrude*>(p.primitive.get())) {
    profile = &re->profile();
  }
  if (!profile || TessellatedAsIs(*profile)) return {p};
  std::vector<Part> out;
  // A region whose rings touch (a hole meeting its outline at a point) as the convex pieces of
  // its triangulation, which meet only along shared sides; otherwise the profile itself.
  auto add = [&](const Profile2D& piece, double deviation) {
    ProfileRings touching;
    if (TessellatedAsIs(piece, &touching) || touching.rings.empty()) {
      out.push_back({Reextruded(*p.primitive, piece), p.worldFromObject, p.origin, {}, deviation});
      return;
    }
    for (std::vector<Vec2>& convex : ConvexPieces(touching))
      out.push_back({Reextruded(*p.primitive, Profile2D::Polygon({std::move(convex)})),
                     p.worldFromObject,
                     p.origin,
                     {},
                     deviation});
  };
  for (const Profile2D& operand : profile->UnionParts()) {
    ProfileRings touching;
    if (TessellatedAsIs(operand, &touching) || !touching.rings.empty()) {
      add(operand, 0);
      continue;
    }
    const ProfileRegion region = ProfileRegionParts(operand, kProfileEllipseSides);
    for (const auto& paths : region.parts)
      add(Profile2D::Polygon(paths), region.deviation * sectionStretch);
  }
  return out;
}

// A primitive's closed mesh in world space (exact for boxes and meshes), and its deviation from
// the primitive in world units (with `extra`, object units, added to its tessellation's).
PolyMesh WorldMesh(const Primitive& p, const Transform& worldFromObject, double* deviation,
                   double extra = 0) {
  Tessellation t;
  if (const auto* mesh = dynamic_cast<const Mesh*>(&p))
    t.mesh = mesh->polymesh();  // as it is, open or closed (a hull needs only its vertices)
  else
    t = Tessellate(p, kHullTessellationLevel, TessellationSide::kOnSurface, p.Bounds());
  for (Vec3& v : t.mesh.vertices) v = worldFromObject.Point(v);
  if (worldFromObject.Determinant() < 0)
    for (auto& tri : t.mesh.triangles) std::swap(tri[1], tri[2]);
  // The transform stretches distances by at most its largest singular value.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(worldFromObject.Matrix().topLeftCorner<3, 3>());
  *deviation = (t.deviation + extra) * svd.singularValues()(0);
  return std::move(t.mesh);
}

// The subtree as a boolean of its leaves' meshes; `deviation` gathers the largest leaf deviation.
MeshCsg SubtreeCsg(const Node& n, const Transform& parent, double* deviation) {
  const Transform t = parent * n.transform;
  MeshCsg out;
  if (n.kind == NodeKind::kPrimitive) {
    const std::vector<Part> parts = ExtrusionParts({n.primitive, t, n.origin, {}, 0});
    for (const Part& part : parts) {
      double d = 0;
      MeshCsg leaf;
      leaf.leaf = WorldMesh(*part.primitive, t, &d, part.extraDeviation);
      *deviation = std::max(*deviation, d);
      if (parts.size() == 1) return leaf;
      out.children.push_back(std::move(leaf));
    }
    out.op = MeshCsg::Op::kUnion;  // an extrusion split into parts
    return out;
  }
  out.op = n.kind == NodeKind::kDifference     ? MeshCsg::Op::kDifference
           : n.kind == NodeKind::kIntersection ? MeshCsg::Op::kIntersection
                                               : MeshCsg::Op::kUnion;
  for (const NodePtr& c : n.children) out.children.push_back(SubtreeCsg(*c, t, deviation));
  return out;
}

// The child's parts: a union contributes its parts (the hull of a union is the hull of its
// parts; a Minkowski sum distributes over a union); a difference or an intersection is
// evaluated with CGAL's corefinement of its leaves' meshes.
void Flatten(const Node& n, const Transform& parent, std::vector<Part>& out, const char* op,
             const SourceLoc& where, bool faceted, SceneBuilder& builder) {
  const Transform t = parent * n.transform;
  const SourceLoc& origin = n.origin.file.empty() ? where : n.origin;
  if (n.kind == NodeKind::kPrimitive) {
    const Part part{n.primitive, t, origin, {}, 0};
    if (faceted) {
      out.push_back(part);
      return;
    }
    std::vector<Part> parts;
    try {
      parts = ExtrusionParts(part);
    } catch (const std::invalid_argument& e) {
      throw InputError(origin, std::string(op) + "() of this " + n.primitive->Name() +
                                   " is not available: its profile's region " + e.what());
    }
    if (parts.size() == 1 && parts[0].primitive == n.primitive) {
      out.push_back(part);
      return;
    }
    // A split extrusion enters by its parts' meshes, with one warning for the largest deviation.
    double largest = 0;
    for (const Part& p : parts) {
      double deviation = 0;
      Part meshed{nullptr, Transform(), origin, {}, 0};
      try {
        meshed.mesh = WorldMesh(*p.primitive, t, &deviation, p.extraDeviation);
      } catch (const std::invalid_argument& e) {
        throw InputError(origin, std::string(op) + "() of this " + n.primitive->Name() +
                                     " is not available: " + e.what());
      }
      largest = std::max(largest, deviation);
      if (!meshed.mesh.triangles.empty()) out.push_back(std::move(meshed));
    }
    if (largest > 0)
      builder.Warn(origin, std::string(op) + "(): the " + n.primitive->Name() +
                               " is hulled through its tessellation (deviation " + Number(largest) +
                               ")");
    return;
  }
  if (n.kind == NodeKind::kUnion || n.kind == NodeKind::kGroup) {
    for (const NodePtr& c : n.children) Flatten(*c, t, out, op, where, faceted, builder);
    return;
  }
  double deviation = 0;
  Part part{nullptr, Transform(), origin, {}, 0};
  try {
    part.mesh = EvaluateMeshCsg(SubtreeCsg(n, parent, &deviation));
  } catch (const std::exception& e) {
    throw InputError(origin, std::string(op) + "() of this " + ToString(n.kind) +
                                 ": its boolean cannot be evaluated (" + e.what() + ")");
  }
  if (deviation > 0)
    builder.Warn(origin, std::string(op) + "(): the " + ToString(n.kind) +
                             " is evaluated on its leaves' tessellation (deviation " +
                             Number(deviation) + ")");
  if (!part.mesh.triangles.empty()) out.push_back(std::move(part));
}

double Volume(const PolyMesh& m) {
  double v = 0;  // the divergence theorem over the closed mesh
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return std::abs(v) / 6;
}

// A closed mesh is convex when it has the volume of its hull.
bool IsConvex(const PolyMesh& m) {
  const double vh = Volume(ConvexHullMesh(m.vertices));
  return vh - Volume(m) <= 1e-9 * vh;
}

// A part that enters by points as a closed world-space mesh (a mesh primitive, a faceted box, an
// exact solid's tessellation with a warning, a subtree's boolean); empty when the part has a
// support function and the exact path takes it.
PolyMesh MeshOf(const Part& p, bool faceted, const char* op, SceneBuilder& builder) {
  if (!p.primitive) return p.mesh;
  const Primitive& prim = *p.primitive;
  Vec3 unused;
  const bool polytope =
      dynamic_cast<const Mesh*>(&prim) || (faceted && dynamic_cast<const Box*>(&prim));
  if (!polytope && !faceted && prim.Support(Vec3(1, 0, 0), &unused)) return {};
  double deviation = 0;
  PolyMesh m;
  try {
    m = WorldMesh(prim, p.worldFromObject, &deviation, p.extraDeviation);
  } catch (const std::invalid_argument& e) {
    throw InputError(
        p.origin, std::string(op) + "() of this " + prim.Name() + " is not available: " + e.what());
  }
  // An exact tessellation (a polygon's prism) hulls exactly: nothing to warn about.
  if (!polytope && deviation > 0)
    builder.Warn(p.origin, std::string(op) + "(): the " + prim.Name() +
                               " is hulled through its tessellation (deviation " +
                               Number(deviation) + ")");
  return m;
}

ConvexShapePtr ShapeOf(const Part& p, std::vector<Vec3> pts) {
  if (!pts.empty()) return ConvexShape::Points(std::move(pts));
  const Mat4& m = p.worldFromObject.Matrix();
  return ConvexShape::Affine(ConvexShape::Of(p.primitive), m.topLeftCorner<3, 3>(),
                             m.topRightCorner<3, 1>());
}

NodePtr Solid(ConvexShapePtr shape, SceneBuilder& builder, const SourceLoc& where) {
  if (ConvexSupport::IsFlat(*shape)) return nullptr;
  return builder.Primitive(where, [&] { return std::make_shared<ConvexSupport>(shape); });
}

NodePtr HullMesh(const std::vector<Vec3>& pts, SceneBuilder& builder, const SourceLoc& where,
                 const char* what) {
  builder.CheckMeshSize(pts.size(), 2 * pts.size(), where, what);
  PolyMesh mesh = ConvexHullMesh(pts);
  if (mesh.triangles.empty()) return nullptr;  // no volume: openscad makes no solid either
  return builder.SolidMesh(std::move(mesh), where, what);
}

// One convex operand of a Minkowski sum: an exact shape, and its points when it is a polytope.
struct Operand {
  ConvexShapePtr shape;
  std::vector<Vec3> points;
};

// A linear_extrude of one polygon with a uniform scale, as convex parts (object space) whose union
// is the solid within *deviation, without a 3-D decomposition (false for other extrusions).
//
// Without twist every cross-section is the profile scaled about the axis, so the extrusion of a
// convex piece of the profile is the hull of its bottom and top (a frustum or a pyramid): the
// profile's convex pieces give the solid exactly (used only in a build without the CGAL
// decomposition).
//
// With a twist the solid is cut into slabs between the sections at f = j / N (N as the
// tessellation's slices), and a convex piece Q of the profile into the hull of its two sections
// s_a R_a Q and s_b R_b Q. A point of that hull at height fraction lambda (section scale s) is
// s (mu R_a q1 + (1 - mu) R_b q2) for q1, q2 in Q and mu = lambda s_a / s, which is
// s (L q + mu (1 - mu) (R_a - R_b)(q1 - q2)) with q = mu q1 + (1 - mu) q2 in Q and L the linear
// interpolation of the turns; |R_a - R_b| = 2 sin(dphi / 2), |L - R(phi_mu)| <= dphi^2 / 8 and
// the turn at mu differs from the turn at lambda by |mu - lambda| dphi, |mu - lambda| s =
// lambda (1 - lambda) |s_a - s_b|. So the hull lies within
//   e(D) = s_max (sin(dphi / 2) D / 2 + qmax dphi^2 / 8) + qmax dsigma dphi / 4
// of the true section point s R(phi_lambda) q (D the piece's diameter), and every true point is
// within e(0) of the hull. The piece's bulge is first order in D: the region is cut into a core
// eroded by a depth w, whose hulls stay inside the solid where e(D) <= s_min w, and a strip
// within w of the boundary cut into cells of side `cell`, whose pieces are small.
bool ExtrusionConvexParts(const LinearExtrude& le, std::vector<std::vector<Vec3>>* parts,
                          double* deviation) {
  if (le.scale().x() != le.scale().y()) return false;
  ProfileRings rings;
  std::string why;
  if (!PolygonProfileRings(le.profile(), &rings, &why)) return false;
  const double scale = le.scale().x(), height = le.height(), z0 = le.z0();
  const double twist = le.twist() * kPi / 180;
  // The section at fraction f: the profile scaled by sigma and turned by -twist f, at height z.
  auto section = [&](const std::vector<Vec2>& piece, double f, std::vector<Vec3>* out) {
    const double sigma = f == 1 ? scale : 1 + (scale - 1) * f;
    const double z = f == 1 ? z0 + height : z0 + f * height;
    if (sigma == 0) {
      out->push_back(Vec3(0, 0, z));
      return;
    }
    const double turn = -twist * f, sn = std::sin(turn), cs = std::cos(turn);
    for (const Vec2& q : piece) {
      const double x = sigma * q.x(), y = sigma * q.y();
      out->push_back(Vec3(cs * x - sn * y, sn * x + cs * y, z));
    }
  };
  double qmax = 0, vmax = 0;
  for (const auto& r : rings.rings)
    for (const Vec2& q : r) {
      qmax = std::max(qmax, q.norm());
      vmax = std::max(vmax, q.cwiseAbs().maxCoeff());
    }
  parts->clear();
  // Without twist CGAL's decomposition, where the build has it, gives fewer and more compact
  // parts than the cap's pieces (faster to trace: a 48-gon hole's prism ⊕ a sphere takes half
  // the time); the pieces serve a build without it.
  if (twist == 0 && ConvexDecompositionAvailable()) return false;
  if (twist == 0) {
    for (const std::vector<Vec2>& piece : ConvexPieces(rings)) {
      std::vector<Vec3> pts;
      section(piece, 0, &pts);
      section(piece, 1, &pts);
      parts->push_back(std::move(pts));
    }
    // The top's points are one product from their true place (none without a scale).
    *deviation = scale != 1 ? Gamma(1) * scale * vmax : 0;
    return true;
  }
  const double step = 2 * kPi / (8 << kHullTessellationLevel);
  const int slices = std::max(
      {1, int(std::ceil(std::abs(twist) / step)), int(std::ceil(std::abs(scale - 1) / step))});
  const double dphi = std::abs(twist) / slices, dsigma = std::abs(scale - 1) / slices;
  Bounds2 b;
  for (const auto& r : rings.rings)
    for (const Vec2& q : r) b.Extend(q);
  const double diameter = (b.hi - b.lo).norm();
  auto bulge = [&](double smax, double d) {
    return smax * (std::sin(0.5 * dphi) * d / 2 + qmax * dphi * dphi / 8) +
           qmax * dsigma * dphi / 4;
  };
  // The core's depth: its hulls stay inside where the sections are at least min(1, scale) (the
  // slabs by a point top leave at most their own small bulge).
  const double sigmaFloor = std::max(std::min(1.0, scale), 0.25);
  const double depth = bulge(std::max(1.0, scale), diameter) / sigmaFloor;
  // Cells of the arc a step sweeps at the largest radius, grown while the parts are too many.
  double cell = std::max(qmax * step, 1e-9 * diameter);
  SlabPieces pieces;
  for (;;) {
    pieces = SplitForSlabs(rings.rings, depth, cell);
    if ((pieces.core.size() + pieces.strip.size()) * size_t(slices) <= kMaxSumPieces) break;
    if (cell > diameter) return false;
    cell *= 1.25;
  }
  const double cellDiameter = cell * std::sqrt(2.0);
  double worst = 0;
  for (int j = 0; j < slices; ++j) {
    const double fa = double(j) / slices, fb = double(j + 1) / slices;
    const double sa = 1 + (scale - 1) * fa, sb = j + 1 == slices ? scale : 1 + (scale - 1) * fb;
    const double smax = std::max(sa, sb), smin = std::min(sa, sb);
    worst = std::max({worst, bulge(smax, cellDiameter),
                      pieces.core.empty() ? 0.0 : bulge(smax, diameter) - smin * depth});
    for (const auto* set : {&pieces.core, &pieces.strip})
      for (const std::vector<Vec2>& piece : *set) {
        std::vector<Vec3> pts;
        section(piece, fa, &pts);
        section(piece, fb, &pts);
        parts->push_back(std::move(pts));
      }
  }
  // The sections' points: a scale and a turn from their true places; the pieces' own rounding.
  *deviation =
      worst + Gamma(8) * std::max(1.0, scale) * qmax + std::max(1.0, scale) * pieces.rounding;
  return true;
}

// A part's convex operands: itself when convex, a linear_extrude of a polygon as its convex parts
// (ExtrusionConvexParts), else (as openscad does) the convex parts of CGAL's Nef decomposition of
// its mesh.
std::vector<Operand> OperandsOf(const Part& p, bool faceted, SceneBuilder& builder) {
  std::vector<Operand> out;
  if (const auto* le = dynamic_cast<const LinearExtrude*>(p.primitive.get()); le && !faceted) {
    std::vector<std::vector<Vec3>> parts;
    double deviation = 0;
    bool split = false;
    try {
      split = ExtrusionConvexParts(*le, &parts, &deviation);
    } catch (const std::invalid_argument&) {
      split = false;  // the mesh and its decomposition below
    }
    if (split) {
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(p.worldFromObject.Matrix().topLeftCorner<3, 3>());
      deviation = (deviation + p.extraDeviation) * svd.singularValues()(0);
      if (deviation > 0)
        builder.Warn(p.origin, "minkowski(): the linear_extrude is summed as " +
                                   std::to_string(parts.size()) + " convex parts (deviation " +
                                   Number(deviation) + ")");
      for (std::vector<Vec3>& pts : parts) {
        for (Vec3& v : pts) v = p.worldFromObject.Point(v);
        out.push_back({ShapeOf(p, pts), std::move(pts)});
      }
      return out;
    }
  }
  PolyMesh mesh = MeshOf(p, faceted, "minkowski", builder);
  if (mesh.vertices.empty()) {
    out.push_back({ShapeOf(p, {}), {}});
    return out;
  }
  if (IsConvex(mesh)) {
    out.push_back({ShapeOf(p, mesh.vertices), mesh.vertices});
    return out;
  }
  std::vector<std::vector<Vec3>> parts;
  try {
    parts = ConvexParts(mesh);
  } catch (const std::exception& e) {
    throw InputError(p.origin, std::string("minkowski() of a non-convex ") +
                                   (p.primitive ? p.primitive->Name() : "solid") +
                                   " is not available: " + e.what());
  }
  for (std::vector<Vec3>& pts : parts) out.push_back({ShapeOf(p, pts), std::move(pts)});
  return out;
}

}  // namespace

NodePtr OpenScadHull(bool minkowski, std::vector<NodePtr> children, bool faceted,
                     SceneBuilder& builder, const SourceLoc& where) {
  const char* op = minkowski ? "minkowski" : "hull";
  const std::string what = std::string(op) + "()";
  // minkowski: a single child is itself (openscad returns it as is).
  if (minkowski && children.size() == 1) return std::move(children.front());
  // Each child's parts.
  std::vector<std::vector<Part>> operands;
  for (const NodePtr& c : children) {
    if (!c) continue;
    std::vector<Part> parts;
    Flatten(*c, Transform(), parts, op, where, faceted, builder);
    if (!parts.empty()) operands.push_back(std::move(parts));
  }
  if (operands.empty()) return nullptr;

  if (!minkowski) {
    std::vector<ConvexShapePtr> shapes;
    std::vector<Vec3> all;
    bool exact = false;
    for (const std::vector<Part>& parts : operands)
      for (const Part& p : parts) {
        std::vector<Vec3> pts = MeshOf(p, faceted, op, builder).vertices;
        exact = exact || pts.empty();
        all.insert(all.end(), pts.begin(), pts.end());
        shapes.push_back(ShapeOf(p, std::move(pts)));
      }
    if (!exact) return HullMesh(all, builder, where, what.c_str());
    return Solid(ConvexShape::Hull(std::move(shapes)), builder, where);
  }

  // Every operand as convex pieces (a union's parts, a non-convex part's decomposition).
  std::vector<std::vector<Operand>> ops;
  size_t pieces = 1;
  for (const std::vector<Part>& parts : operands) {
    std::vector<Operand> row;
    for (const Part& p : parts) {
      std::vector<Operand> convex = OperandsOf(p, faceted, builder);
      for (Operand& o : convex) row.push_back(std::move(o));
    }
    if (row.empty()) continue;  // an empty part adds nothing (as an empty child)
    pieces *= row.size();
    if (pieces > kMaxSumPieces)
      throw InputError(where, what + ": the children's convex parts expand into more than " +
                                  std::to_string(kMaxSumPieces) + " convex sums");
    ops.push_back(std::move(row));
  }
  if (ops.empty()) return nullptr;
  std::vector<NodePtr> sums;
  std::vector<size_t> pick(ops.size(), 0);
  for (size_t n = 0; n < pieces; ++n) {
    bool allPoints = true;
    std::vector<ConvexShapePtr> shapes;
    for (size_t i = 0; i < ops.size(); ++i) {
      shapes.push_back(ops[i][pick[i]].shape);
      allPoints = allPoints && !ops[i][pick[i]].points.empty();
    }
    NodePtr piece;
    if (allPoints) {
      // Polytopes: the sum is the hull of the vertex sums (openscad's way).
      std::vector<Vec3> sum{Vec3::Zero()};
      for (size_t i = 0; i < ops.size(); ++i) {
        const std::vector<Vec3>& pts = ops[i][pick[i]].points;
        builder.CheckMeshSize(sum.size() * pts.size(), 0, where, what);
        std::vector<Vec3> next;
        next.reserve(sum.size() * pts.size());
        for (const Vec3& a : sum)
          for (const Vec3& b : pts) next.push_back(a + b);
        // Only the hull's vertices matter for the next operand.
        if (i + 1 < ops.size()) {
          const PolyMesh h = ConvexHullMesh(next);
          if (!h.vertices.empty()) next = h.vertices;
        }
        sum = std::move(next);
      }
      piece = HullMesh(sum, builder, where, what.c_str());
    } else {
      piece = Solid(ConvexShape::Sum(std::move(shapes)), builder, where);
    }
    if (piece) sums.push_back(std::move(piece));
    for (size_t i = 0; i < pick.size(); ++i) {  // the next combination
      if (++pick[i] < ops[i].size()) break;
      pick[i] = 0;
    }
  }
  if (sums.empty()) return nullptr;
  if (sums.size() == 1) return std::move(sums.front());
  return builder.Operator(NodeKind::kUnion, std::move(sums), where);
}

}  // namespace csgrt

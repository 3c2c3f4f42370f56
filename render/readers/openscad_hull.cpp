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

// Whether the extrusions' own tessellation takes the profile: one ellipse, or one polygon whose
// paths neither cross nor touch.
bool TessellatedAsIs(const Profile2D& profile) {
  if (profile.LeafCount() != 1) return false;
  if (profile.Element(0).kind == ProfileElement::kEllipse) return true;
  ProfileRings rings;
  std::string why;
  return PolygonProfileRings(profile, &rings, &why);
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
  for (const Profile2D& operand : profile->UnionParts()) {
    if (TessellatedAsIs(operand)) {
      out.push_back({Reextruded(*p.primitive, operand), p.worldFromObject, p.origin, {}, 0});
      continue;
    }
    const ProfileRegion region = ProfileRegionParts(operand, kProfileEllipseSides);
    for (const auto& paths : region.parts)
      out.push_back({Reextruded(*p.primitive, Profile2D::Polygon(paths)),
                     p.worldFromObject,
                     p.origin,
                     {},
                     region.deviation * sectionStretch});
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

// A part's convex operands: itself when convex, else (as openscad does) the convex parts of
// CGAL's Nef decomposition of its mesh.
std::vector<Operand> OperandsOf(const Part& p, bool faceted, SceneBuilder& builder) {
  PolyMesh mesh = MeshOf(p, faceted, "minkowski", builder);
  std::vector<Operand> out;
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

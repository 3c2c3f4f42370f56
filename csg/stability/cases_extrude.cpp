// Extrusions: a wall 1e-6 thick, a profile touching the axis, a thin revolved torus, caps
// coincident with other solids' faces, and models 1e6 from the origin. The references are
// __float128 solids written here from the profile's own points (nothing from the span code).
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/box.h"
#include "primitives/linear_extrude.h"
#include "primitives/rotate_extrude.h"

namespace csgrt::stability {
namespace {

using ref::Q;
using ref::QRay;
using ref::QVec;
NodePtr P(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "", bool known = false) {
  AddCase(v, "extrude", std::move(name), std::move(quantity), std::move(run), std::move(note),
          known);
}

using Paths = std::vector<std::vector<Vec2>>;

// Even-odd membership of (x, y) in the paths, in Q.
bool InPaths(const Paths& paths, Q x, Q y) {
  bool in = false;
  for (const std::vector<Vec2>& path : paths)
    for (size_t i = 0, j = path.size() - 1; i < path.size(); j = i++) {
      const Q ax = path[i].x(), ay = path[i].y(), bx = path[j].x(), by = path[j].y();
      if ((ay > y) != (by > y) && x < ax + (y - ay) * (bx - ax) / (by - ay)) in = !in;
    }
  return in;
}

// linear_extrude of polygon paths from z0 to z1 without scale or twist: a prism. Crossings are
// the caps' and the walls' planes.
class PrismRef final : public ref::Solid {
 public:
  PrismRef(Paths paths, Q z0, Q z1) : paths_(std::move(paths)), z0_(z0), z1_(z1) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    if (r.d.z != 0) {
      ts.push_back((z0_ - r.o.z) / r.d.z);
      ts.push_back((z1_ - r.o.z) / r.d.z);
    }
    for (const std::vector<Vec2>& path : paths_)
      for (size_t i = 0, j = path.size() - 1; i < path.size(); j = i++) {
        // The wall's plane: n . (p - a) = 0 with n the edge's normal in xy.
        const Q ax = path[j].x(), ay = path[j].y();
        const Q nx = Q(path[i].y()) - ay, ny = ax - Q(path[i].x());
        const Q den = nx * r.d.x + ny * r.d.y;
        if (den != 0) ts.push_back((nx * (ax - r.o.x) + ny * (ay - r.o.y)) / den);
      }
  }
  bool Inside(const QVec& p) const override {
    return p.z > z0_ && p.z < z1_ && InPaths(paths_, p.x, p.y);
  }

 private:
  Paths paths_;
  Q z0_, z1_;
};

// rotate_extrude (a full turn) of polygon paths in the (r, z) half-plane: each edge sweeps a cone,
// a cylinder or an annulus, met where a quadratic in t vanishes.
class RevolvedRef final : public ref::Solid {
 public:
  explicit RevolvedRef(Paths paths) : paths_(std::move(paths)) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    for (const std::vector<Vec2>& path : paths_)
      for (size_t i = 0, j = path.size() - 1; i < path.size(); j = i++) {
        const Q ar = path[j].x(), az = path[j].y(), br = path[i].x(), bz = path[i].y();
        if (az == bz) {  // an annulus in the plane z = az
          if (r.d.z != 0) ts.push_back((az - r.o.z) / r.d.z);
          continue;
        }
        // x^2 + y^2 = (ar + k (z - az))^2 with z = oz + t dz.
        const Q k = (br - ar) / (bz - az);
        const Q c0 = ar + k * (r.o.z - az), c1 = k * r.d.z;
        const Q c[3] = {r.o.x * r.o.x + r.o.y * r.o.y - c0 * c0,
                        2 * (r.o.x * r.d.x + r.o.y * r.d.y) - 2 * c0 * c1,
                        r.d.x * r.d.x + r.d.y * r.d.y - c1 * c1};
        ref::PolynomialRoots(c, 2, ts);
      }
  }
  bool Inside(const QVec& p) const override {
    return InPaths(paths_, ref::Sqrt(p.x * p.x + p.y * p.y), p.z);
  }

 private:
  Paths paths_;
};

Bounds3 BoxOf(const Vec3& lo, const Vec3& hi) {
  Bounds3 b;
  b.lo = lo;
  b.hi = hi;
  return b;
}

StabilityMeasurement Compare(const CsgTree& tree, const ref::Solid& solid,
                             const std::vector<Ray>& rays, double scale) {
  return MismatchMeasurement(CompareWithReference(tree, solid, rays, TRange{0, kInf}, scale));
}

// A square ring: [0, 1]^2 minus [w, 1 - w]^2, moved by (s, s).
Paths SquareRing(double w, double s) {
  return {{{s, s}, {s + 1, s}, {s + 1, s + 1}, {s, s + 1}},
          {{s + w, s + w}, {s + 1 - w, s + w}, {s + 1 - w, s + 1 - w}, {s + w, s + 1 - w}}};
}

}  // namespace

void AddExtrudeCases(std::vector<StabilityCase>& v) {
  const std::string mismatch = "rays with a wrong span vs __float128";
  Add(v, "extrude_wall_1e-6", mismatch, [] {
    // Every ray crosses the wall twice or four times, each crossing 1e-6 / cos thick.
    const Paths ring = SquareRing(1e-6, 0);
    const CsgTree tree(*P(std::make_shared<LinearExtrude>(Profile2D::Polygon(ring), 1.0)));
    return Compare(tree, PrismRef(ring, 0, 1),
                   RaysThrough(BoxOf(Vec3::Zero(), Vec3::Ones()), 2000, 81), 2);
  });
  Add(v, "extrude_wall_1e-6_far_1e6", mismatch, [] {
    const Paths ring = SquareRing(1e-6, 1e6);
    const CsgTree tree(*P(std::make_shared<LinearExtrude>(Profile2D::Polygon(ring), 1.0)));
    return Compare(tree, PrismRef(ring, 0, 1),
                   RaysThrough(BoxOf(Vec3(1e6, 1e6, 0), Vec3(1e6 + 1, 1e6 + 1, 1)), 2000, 82), 2e6);
  });
  Add(v, "rotate_extrude_touching_axis", mismatch, [] {
    // The triangle (0, 0), (1, 0), (0, 1) revolved is a cone with its apex and its axis on the
    // profile's edge x = 0; rays through the axis and the apex among them.
    const Paths tri = {{{0, 0}, {1, 0}, {0, 1}}};
    const CsgTree tree(*P(std::make_shared<RotateExtrude>(Profile2D::Polygon(tri))));
    std::vector<Ray> rays = RaysThrough(BoxOf(Vec3(-1, -1, 0), Vec3(1, 1, 1)), 2000, 83);
    std::mt19937_64 rng(84);
    std::uniform_real_distribution<double> z(0, 1);
    for (int i = 0; i < 200; ++i) {  // through a point of the axis, the apex included
      const Vec3 d = RandomDirection(rng), p(0, 0, i == 0 ? 1 : z(rng));
      rays.push_back(Ray{p - 4 * d, d});
    }
    return Compare(tree, RevolvedRef(tri), rays, 2);
  });
  Add(v, "rotate_extrude_thin_torus_1e-3", mismatch, [] {
    // A circle of radius 1e-3 at distance 1 from the axis: the torus solver's stiff case,
    // reached through the profile.
    const CsgTree tree(*P(std::make_shared<RotateExtrude>(Profile2D::Circle(Vec2(1, 0), 1e-3))));
    std::mt19937_64 rng(85);
    std::uniform_real_distribution<double> ang(0, 2 * kPi), rad(0, 0.95);
    std::vector<Ray> rays;
    for (int i = 0; i < 1000; ++i) {
      const double a = ang(rng), b = ang(rng), s = rad(rng) * 1e-3;
      const Vec3 target((1 + s * std::cos(b)) * std::cos(a), (1 + s * std::cos(b)) * std::sin(a),
                        s * std::sin(b));
      const Vec3 d = RandomDirection(rng);
      rays.push_back(Ray{target - 3 * d, d});
    }
    return Compare(tree, *ref::MakeTorusZ(QVec(0, 0, 0), 1, Q(1e-3)), rays, 2);
  });
  Add(v, "extrude_cap_on_box_union", mismatch, [] {
    // The extrusion's top cap is the box's bottom face: the union is one box [0, 1]^2 x [0, 2].
    const Paths square = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    const CsgTree tree(
        *MakeUnion(Nodes(P(std::make_shared<LinearExtrude>(Profile2D::Polygon(square), 1.0)),
                         P(std::make_shared<Box>(Vec3(0, 0, 1), Vec3(1, 1, 2))))));
    return Compare(tree, *ref::MakeBox(QVec(0, 0, 0), QVec(1, 1, 2)),
                   RaysThrough(BoxOf(Vec3::Zero(), Vec3(1, 1, 2)), 2000, 86), 3);
  });
  Add(v, "box_minus_extrude_sharing_a_cap", mismatch, [] {
    // [0, 1]^2 x [0, 2] minus the extrusion of [0, 1]^2 to z = 1 leaves [0, 1]^2 x [1, 2], with
    // no sliver on the shared faces.
    const Paths square = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    const CsgTree tree(*MakeDifference(
        Nodes(P(std::make_shared<Box>(Vec3(0, 0, 0), Vec3(1, 1, 2))),
              P(std::make_shared<LinearExtrude>(Profile2D::Polygon(square), 1.0)))));
    return Compare(tree, *ref::MakeBox(QVec(0, 0, 1), QVec(1, 1, 2)),
                   RaysThrough(BoxOf(Vec3::Zero(), Vec3(1, 1, 2)), 2000, 87), 3);
  });
  Add(v, "rotate_extrude_ring_far_1e6", mismatch, [] {
    // The ring [2, 3] x [0, 1] revolved, moved 1e6 away by the tree's transform.
    const Paths ring = {{{2, 0}, {3, 0}, {3, 1}, {2, 1}}};
    const Vec3 shift(1e6, -1e6, 1e6);
    const CsgTree tree(*Transformed(P(std::make_shared<RotateExtrude>(Profile2D::Polygon(ring))),
                                    Transform::Translate(shift)));
    const auto solid =
        ref::MakeScaledTranslated(std::make_shared<RevolvedRef>(ring), 1, QVec(shift));
    return Compare(tree, *solid,
                   RaysThrough(BoxOf(shift - Vec3(3, 3, 0), shift + Vec3(3, 3, 1)), 2000, 88), 2e6);
  });
}

}  // namespace csgrt::stability

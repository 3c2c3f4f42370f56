// Scenes built in code for the renderer's tests and golden images (no scene reader needed).
#pragma once

#include <memory>
#include <random>
#include <utility>

#include "csg/node.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"
#include "primitives/triangle.h"
#include "render/scene.h"

namespace csgrt::testscenes {

inline NodePtr SphereNode(const Vec3& c, double r, int material = kNoMaterial) {
  return MakePrimitive(std::make_shared<Sphere>(c, r), material);
}
inline NodePtr BoxNode(const Vec3& lo, const Vec3& hi, int material = kNoMaterial) {
  return MakePrimitive(std::make_shared<Box>(lo, hi), material);
}
inline NodePtr CylinderNode(const Vec3& p0, const Vec3& p1, double r, int material = kNoMaterial) {
  return MakePrimitive(std::make_shared<Cylinder>(p0, p1, r), material);
}

inline Camera LookAt(const Vec3& eye, const Vec3& target, double fov = 40) {
  Camera c;
  c.kind = Camera::Kind::kPerspective;
  c.eye = eye;
  c.direction = target - eye;
  c.up = Vec3(0, 1, 0);
  c.fovDegrees = fov;
  return c;
}

inline int AddMaterial(Scene& s, const char* name, const Vec3& kd) {
  Material m;
  m.name = name;
  m.diffuse = kd;
  s.materials.push_back(m);
  return static_cast<int>(s.materials.size() - 1);
}

inline Light PointLight(const Vec3& p, const Vec3& intensity) {
  Light l;
  l.kind = Light::Kind::kPoint;
  l.position = p;
  l.color = intensity;
  return l;
}

inline Light DirectionalLight(const Vec3& dir, const Vec3& color) {
  Light l;
  l.kind = Light::Kind::kDirectional;
  l.direction = dir;
  l.color = color;
  return l;
}

// The classic CSG figure: (cube n sphere) - three axis cylinders.
inline Scene Classic() {
  Scene s;
  s.camera = LookAt(Vec3(3, 2.5, 4), Vec3(0, 0, 0), 35);
  s.cameraGiven = true;
  s.width = 160;
  s.height = 120;
  s.background = Vec3(0.1, 0.1, 0.15);
  const int red = AddMaterial(s, "red", Vec3(0.9, 0.2, 0.2));
  const int blue = AddMaterial(s, "blue", Vec3(0.2, 0.3, 0.9));
  const int green = AddMaterial(s, "green", Vec3(0.2, 0.8, 0.3));
  s.lights.push_back(PointLight(Vec3(5, 8, 6), Vec3(120, 120, 120)));
  NodePtr body = MakeIntersection(
      Nodes(BoxNode(Vec3(-1, -1, -1), Vec3(1, 1, 1), red), SphereNode(Vec3::Zero(), 1.35, blue)));
  const double r = 0.55, h = 1.5;
  s.root =
      MakeDifference(Nodes(std::move(body), CylinderNode(Vec3(-h, 0, 0), Vec3(h, 0, 0), r, green),
                           CylinderNode(Vec3(0, -h, 0), Vec3(0, h, 0), r, green),
                           CylinderNode(Vec3(0, 0, -h), Vec3(0, 0, h), r, green)));
  return s;
}

// A 2-unit cube minus n random spheres (radius 0.05 .. 0.2), seeded.
inline Scene CubeMinusSpheres(int n, unsigned seed = 7) {
  Scene s;
  s.camera = LookAt(Vec3(2.6, 2.2, 3.4), Vec3(0, 0, 0), 40);
  s.cameraGiven = true;
  s.width = 160;
  s.height = 120;
  const int grey = AddMaterial(s, "grey", Vec3(0.8, 0.8, 0.75));
  const int orange = AddMaterial(s, "orange", Vec3(0.95, 0.5, 0.1));
  s.lights.push_back(PointLight(Vec3(4, 6, 5), Vec3(90, 90, 90)));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-1, 1), rad(0.05, 0.2);
  std::vector<NodePtr> kids;
  kids.push_back(BoxNode(Vec3(-1, -1, -1), Vec3(1, 1, 1), grey));
  for (int i = 0; i < n; ++i) {
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    kids.push_back(SphereNode(c, rad(rng), orange));
  }
  s.root = MakeDifference(std::move(kids));
  return s;
}

// A torus cut by a box, on a half-space floor, with a triangle behind: every primitive kind
// that is not a mesh, and a directional light.
inline Scene TorusOnFloor() {
  Scene s;
  s.camera = LookAt(Vec3(0, 2.2, 4.5), Vec3(0, 0.2, 0), 40);
  s.cameraGiven = true;
  s.width = 160;
  s.height = 120;
  const int gold = AddMaterial(s, "gold", Vec3(0.9, 0.7, 0.2));
  const int floor = AddMaterial(s, "floor", Vec3(0.6, 0.6, 0.6));
  const int tri = AddMaterial(s, "tri", Vec3(0.3, 0.6, 0.9));
  s.lights.push_back(DirectionalLight(Vec3(-0.4, -1, -0.3), Vec3(0.9, 0.9, 0.9)));
  NodePtr torus = MakePrimitive(
      std::make_shared<Torus>(Vec3(0, 0.4, 0), Vec3(0.3, 1, 0.2).normalized(), 1.0, 0.35), gold);
  NodePtr cut = MakeDifference(Nodes(std::move(torus), BoxNode(Vec3(0, 0.4, 0), Vec3(2, 2, 2))));
  // The floor: a half-space y <= -0.5 intersected with a slab box, so it is bounded.
  NodePtr ground =
      MakeIntersection(Nodes(MakePrimitive(std::make_shared<HalfSpace>(Vec3(0, 1, 0), -0.5), floor),
                             BoxNode(Vec3(-3, -1, -3), Vec3(3, 0, 3), floor)));
  NodePtr triangle =
      MakePrimitive(std::make_shared<Triangle>(Vec3(-2.5, -0.5, -2), Vec3(-0.5, -0.5, -2.5),
                                               Vec3(-1.5, 1.8, -2.2)),
                    tri);
  s.root = MakeUnion(Nodes(std::move(cut), std::move(ground), std::move(triangle)));
  return s;
}

// One sphere, seen by the seed's orthographic camera.
inline Scene OrthoSphere(double radius, double viewSize, int size) {
  Scene s;
  s.camera.kind = Camera::Kind::kOrthographic;
  s.camera.eye = Vec3(0, 0, 10);
  s.camera.direction = Vec3(0, 0, -1);
  s.camera.up = Vec3(0, 1, 0);
  s.camera.size = viewSize;
  s.camera.hitsBehindEye = true;
  s.cameraGiven = true;
  s.width = s.height = size;
  s.root = SphereNode(Vec3::Zero(), radius);
  return s;
}

}  // namespace csgrt::testscenes

// Every primitive's constructor refuses what it cannot represent, with a std::invalid_argument
// that names the primitive, so readers can pass the message on with the input's location instead
// of re-checking the numbers themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"
#include "primitives/triangle.h"

namespace csgrt {
namespace {

const double kNaN = std::nan("");

// The message of the std::invalid_argument f throws, or "" when it throws nothing.
std::string Refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

struct Case {
  std::string what;
  std::string prefix;  // the message starts with the primitive's name
  std::function<void()> make;
};

TEST(Constructors, RefuseNonFiniteAndDegenerateInputByName) {
  const Vec3 o(0, 0, 0), z(0, 0, 1), nanV(kNaN, 0, 0), infV(0, kInf, 0);
  const double big = 1e308;
  const std::vector<Case> cases = {
      {"box nan corner", "box:", [&] { Box(nanV, Vec3(1, 1, 1)); }},
      {"box inf corner", "box:", [&] { Box(o, infV); }},
      {"box flat", "box:", [&] { Box(o, Vec3(1, 0, 1)); }},
      {"sphere nan centre", "sphere:", [&] { Sphere(nanV, 1); }},
      {"sphere inf centre", "sphere:", [&] { Sphere(infV, 1); }},
      {"sphere nan radius", "sphere:", [&] { Sphere(o, kNaN); }},
      {"sphere inf radius", "sphere:", [&] { Sphere(o, kInf); }},
      {"sphere zero radius", "sphere:", [&] { Sphere(o, 0); }},
      {"sphere bounds overflow", "sphere:", [&] { Sphere(Vec3(big, 0, 0), big); }},
      {"cone nan end", "cone/cylinder:", [&] { Cone(nanV, z, 1, 1); }},
      {"cone inf radius", "cone/cylinder:", [&] { Cone(o, z, kInf, 1); }},
      {"cone nan radius", "cone/cylinder:", [&] { Cone(o, z, 1, kNaN); }},
      {"cone zero height", "cone/cylinder:", [&] { Cone(z, z, 1, 1); }},
      {"cone height overflow",
       "cone/cylinder:", [&] { Cone(Vec3(-big, 0, 0), Vec3(big, 0, 0), 1, 1); }},
      {"cone bounds overflow",
       "cone/cylinder:", [&] { Cone(Vec3(0, big, 0), Vec3(1, big, 0), big, 1); }},
      {"cylinder zero radius", "cone", [&] { Cylinder(o, z, 0); }},
      {"torus nan centre", "torus:", [&] { Torus(nanV, z, 1, 0.5); }},
      {"torus nan axis", "torus:", [&] { Torus(o, nanV, 1, 0.5); }},
      {"torus inf axis", "torus:", [&] { Torus(o, infV, 1, 0.5); }},
      {"torus zero axis", "torus:", [&] { Torus(o, o, 1, 0.5); }},
      {"torus inf major", "torus:", [&] { Torus(o, z, kInf, 0.5); }},
      {"torus nan minor", "torus:", [&] { Torus(o, z, 1, kNaN); }},
      {"torus ratio overflow", "torus:", [&] { Torus(o, z, 1e-300, 1e10); }},
      {"torus bounds overflow", "torus:", [&] { Torus(Vec3(big, 0, 0), z, big, 1); }},
      {"halfspace nan normal", "halfspace:", [&] { HalfSpace(nanV, 1); }},
      {"halfspace inf normal", "halfspace:", [&] { HalfSpace(infV, 1); }},
      {"halfspace zero normal", "halfspace:", [&] { HalfSpace(o, 1); }},
      {"halfspace inf offset", "halfspace:", [&] { HalfSpace(z, kInf); }},
      {"halfspace nan offset", "halfspace:", [&] { HalfSpace(z, kNaN); }},
      {"triangle nan vertex", "triangle:", [&] { Triangle(o, nanV, z); }},
      {"triangle inf vertex", "triangle:", [&] { Triangle(o, infV, z); }},
      {"triangle collinear", "triangle:", [&] { Triangle(o, z, 2 * z); }},
      {"triangle normal overflow",
       "triangle:", [&] { Triangle(Vec3(-big, 0, 0), Vec3(big, 0, 0), Vec3(0, big, 0)); }},
  };
  for (const Case& c : cases) {
    const std::string message = Refusal(c.make);
    EXPECT_EQ(message.rfind(c.prefix, 0), 0u) << c.what << ": \"" << message << "\"";
  }
}

TEST(Constructors, AcceptLargeAndSmallButRepresentableInput) {
  // The checks above refuse overflow, not size: these are all fine.
  EXPECT_NO_THROW(Torus(Vec3(0, 0, 0), Vec3(1e200, 1e200, 0), 1, 0.5));  // |axis| overflows
  EXPECT_NO_THROW(Torus(Vec3(0, 0, 0), Vec3(0, 1e-200, 0), 1, 0.5));     // |axis|^2 underflows
  EXPECT_NO_THROW(Sphere(Vec3(1e300, 0, 0), 1e-300));
  EXPECT_NO_THROW(Cone(Vec3(0, 0, 0), Vec3(0, 0, 1e150), 1e150, 0));
  EXPECT_NO_THROW(Triangle(Vec3(0, 0, 0), Vec3(1e150, 0, 0), Vec3(0, 1e150, 0)));
  const Torus t(Vec3(0, 0, 0), Vec3(0, 1e-200, 0), 1, 0.5);
  EXPECT_EQ(t.axis(), Vec3(0, 1, 0));
}

}  // namespace
}  // namespace csgrt

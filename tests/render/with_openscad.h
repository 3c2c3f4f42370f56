// Tests that run Debian's openscad: a fixture with a scratch folder, and the comparison of a
// --facets=openscad scene's spans with the mesh openscad exports from the same model.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "csg/tree.h"
#include "primitives/mesh.h"
#include "render/readers/openscad_scad.h"
#include "render/readers/scene_load.h"

namespace csgrt {

inline bool RunOpenScad(const std::string& args) {
  const std::string cmd = "openscad " + args + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

class WithOpenScad : public ::testing::Test {
 protected:
  void SetUp() override {
    if (FindOpenScad().empty()) GTEST_SKIP() << "openscad is not on the PATH (CI installs it)";
    dir_ = std::filesystem::temp_directory_path() /
           ("csgrt-openscad-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

// csgrt's --facets=openscad spans of a whole model against the mesh openscad exports from it
// (its own CGAL booleans), on random rays.
inline void CompareWithStl(const Scene& scene, const PolyMesh& stlMesh, int rays, uint32_t seed) {
  const CsgTree tree = CompileSceneTree(scene);
  const Mesh stl(stlMesh);
  const Bounds3 b = stl.Bounds();
  const double scale = b.Scale();
  // The STL's coordinates are the exact result rounded to 6 significant digits: each moves by
  // at most 5e-6 of the largest coordinate, so a crossing at angle cos to the face moves by at
  // most sqrt(3) * that / |cos| along a unit ray (times 2: both sides of a thin wall).
  const double delta = 5e-6 * scale * std::sqrt(3.0) * 2;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  int compared = 0, grazing = 0;
  EvalScratch scratch;
  for (int i = 0; i < rays; ++i) {
    const Vec3 target = b.Center() + 0.5 * b.Diagonal().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    Vec3 dir(u(rng), u(rng), u(rng));
    if (dir.norm() < 0.1) continue;
    dir.normalize();
    const Ray r{target - 3 * scale * dir, dir};
    SpanList ours, theirs;
    tree.Spans(r, TRange{0, kInf}, ours, scratch);
    stl.Spans(r, TRange{0, kInf}, 0, theirs);
    // Rays that cross a face at a grazing angle have no useful bound: skip them (counted).
    double minCos = 1;
    for (size_t k = 0; k < 2 * ours.size(); ++k)
      minCos = std::min(minCos, std::abs(tree.WorldNormal(r, ours.BoundaryAt(k)).dot(dir)));
    if (minCos < 0.05) {
      ++grazing;
      continue;
    }
    ++compared;
    ASSERT_EQ(ours.size(), theirs.size())
        << "ray " << i << " " << ToString(r.o) << " " << ToString(r.d) << "\nours   "
        << ours.ToString() << "\ntheirs " << theirs.ToString();
    for (size_t k = 0; k < 2 * ours.size(); ++k)
      EXPECT_NEAR(ours.BoundaryAt(k).t, theirs.BoundaryAt(k).t, delta / minCos)
          << "ray " << i << " boundary " << k;
  }
  EXPECT_GT(compared, rays * 8 / 10) << grazing << " grazing rays skipped";
}

}  // namespace csgrt

// SaveMesh writes through the atomic writer: a write that fails part way (a file-size limit, a
// full disk) leaves an earlier mesh byte for byte as it was and no temporary file, and says why;
// a bad extension or a missing folder fails before anything is created.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "csg/base/output_file.h"
#include "csg/output_failures.h"
#include "csg/read_back.h"
#include "render/readers/mesh_io.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using testing::Listing;
using testing::Slurp;

fs::path TestDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("csgrt_save_mesh_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A height-field sheet of n x n cells (2n^2 triangles): for n = 40, every format is well past a
// 4 KiB limit. SaveMesh and LoadMesh do not need a solid.
PolyMesh Grid(int n) {
  PolyMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back(Vec3(i, j, 0.01 * i * j));
  auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// For each format: an earlier file, then SaveMesh inside `failing` (which makes writes fail);
// the earlier file must be intact, nothing else in the folder, and the error must say why.
void ExpectEveryFormatKeepsTheEarlierFile(
    const fs::path& dir, const std::string& why,
    const std::function<void(std::function<void()>)>& failing) {
  const PolyMesh mesh = Grid(40);
  for (const char* ext : {".obj", ".off", ".stl"}) {
    const fs::path path = dir / (std::string("mesh") + ext);
    std::ofstream(path, std::ios::binary) << "an earlier mesh";
    const std::vector<std::string> before = Listing(dir);
    std::string error;
    bool threw = false;
    // Nothing is printed while writes fail: the test log may be a file under the same limit.
    failing([&] {
      try {
        SaveMesh(mesh, path.string());
      } catch (const OutputError& e) {
        threw = true;
        error = e.what();
      }
    });
    EXPECT_TRUE(threw) << ext;
    EXPECT_NE(error.find(path.string()), std::string::npos) << error;
    EXPECT_NE(error.find(why), std::string::npos) << error;
    EXPECT_EQ(Slurp(path), "an earlier mesh") << ext;
    EXPECT_EQ(Listing(dir), before) << ext;  // no temporary file left
    // And with room, the same call writes the whole mesh.
    SaveMesh(mesh, path.string());
    EXPECT_EQ(LoadMesh(path.string()).triangles.size(), mesh.triangles.size()) << ext;
    EXPECT_EQ(Listing(dir), before) << ext;
  }
}

TEST(SaveMesh, UnderAFileSizeLimitKeepsTheEarlierFile) {
  const fs::path d = TestDir("fsize");
  ExpectEveryFormatKeepsTheEarlierFile(d, "file too large (file-size limit)",
                                       [](const std::function<void()>& write) {
                                         testing::FileSizeLimit limit(4096);
                                         ASSERT_TRUE(limit.ok());
                                         write();
                                       });
  fs::remove_all(d);
}

TEST(SaveMesh, OnAFullDiskKeepsTheEarlierFile) {
  const fs::path d = TestDir("full");
  {
    testing::SmallTmpfs disk(d / "disk", "2m");
    if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    const fs::path diskDir = d / "disk";
    ExpectEveryFormatKeepsTheEarlierFile(diskDir, "disk full",
                                         [&](const std::function<void()>& write) {
                                           testing::FillUntilFree(diskDir, "filler", 8192);
                                           write();
                                           fs::remove(diskDir / "filler");
                                         });
  }
  fs::remove_all(d);
}

TEST(SaveMesh, NothingCreatedForABadExtensionOrAMissingFolder) {
  const fs::path d = TestDir("refused");
  const PolyMesh mesh = Grid(2);
  EXPECT_THROW(SaveMesh(mesh, (d / "mesh.ply").string()), InputError);
  EXPECT_THROW(SaveMesh(mesh, (d / "no" / "mesh.obj").string()), OutputError);
  EXPECT_TRUE(fs::is_empty(d));
  fs::remove_all(d);
}

}  // namespace
}  // namespace csgrt

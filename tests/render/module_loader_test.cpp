// The loader both run-time modules share (render/modules/module_loader.h): where it looks, and
// what it says of each place it tried.
#include "render/modules/module_loader.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <string>
#include <vector>

#include "tests/render/scratch_files.h"

namespace csgrt {
namespace {

constexpr const char* kVariable = "CSGRT_TEST_LOADER_MODULE";

// A real shared library that this process has loaded already (the one dlopen comes from), so
// that opening it again costs nothing.
std::string LoadedLibrary() {
  Dl_info info{};
  if (!::dladdr(reinterpret_cast<void*>(&::dlopen), &info) || !info.dli_fname) return "";
  return info.dli_fname;
}

class ModuleLoader : public testing::ScratchFiles {
 protected:
  ModuleLoader() : ScratchFiles("csgrt_module_loader") {}
  void TearDown() override {
    ::unsetenv(kVariable);
    ScratchFiles::TearDown();
  }
};

TEST_F(ModuleLoader, TheVariableAloneWhenSet) {
  ASSERT_EQ(::setenv(kVariable, "/some/where/libx.so", 1), 0);
  EXPECT_EQ(ModuleCandidates(kVariable, "libx.so", "/build/libx.so"),
            std::vector<std::string>{"/some/where/libx.so"});
  // Set but empty: as if unset.
  ASSERT_EQ(::setenv(kVariable, "", 1), 0);
  EXPECT_EQ(ModuleCandidates(kVariable, "libx.so", "/build/libx.so").back(), "/build/libx.so");
}

TEST_F(ModuleLoader, InstalledFolderThenBesideTheProgramThenTheBuild) {
  ::unsetenv(kVariable);
  const std::vector<std::string> c = ModuleCandidates(kVariable, "libx.so", "/build/libx.so");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NE(c[0].find("/csgrt/libx.so"), std::string::npos) << c[0];
  EXPECT_EQ(c[0].find(".."), std::string::npos) << c[0];  // normalized
  EXPECT_EQ(c[1].substr(c[1].rfind('/')), "/libx.so") << c[1];
  EXPECT_EQ(c[2], "/build/libx.so");
  // A build without the module looks only where the variable says.
  EXPECT_TRUE(ModuleCandidates(kVariable, "libx.so", nullptr).empty());
}

TEST_F(ModuleLoader, EachRefusedPlaceIsNamedWithItsReason) {
  const std::string library = LoadedLibrary();
  ASSERT_FALSE(library.empty());
  const std::string missing = (dir_ / "missing.so").string();
  const std::string notALibrary = Write("text.so", "not a shared library\n");
  int binds = 0;
  std::string tried;
  const auto rejectAll = [&binds](void*) {
    ++binds;
    return false;
  };
  void* handle =
      LoadModule({missing, notALibrary, library}, RTLD_LAZY | RTLD_LOCAL, rejectAll, &tried);
  EXPECT_EQ(handle, nullptr);
  EXPECT_EQ(binds, 1);  // only the real library reaches the binder
  EXPECT_NE(tried.find("\n  " + missing + " (no such file)"), std::string::npos) << tried;
  EXPECT_NE(tried.find("\n  " + notALibrary + " ("), std::string::npos) << tried;
  EXPECT_EQ(tried.find(notALibrary + " (no such file)"), std::string::npos) << tried;
  EXPECT_NE(tried.find("\n  " + library + " (built for another version of csgrt)"),
            std::string::npos)
      << tried;
}

TEST_F(ModuleLoader, TheFirstAcceptedModuleIsReturned) {
  const std::string library = LoadedLibrary();
  ASSERT_FALSE(library.empty());
  const std::string missing = (dir_ / "missing.so").string();
  std::string tried;
  void* bound = nullptr;
  void* handle = LoadModule(
      {missing, library, library}, RTLD_LAZY | RTLD_LOCAL,
      [&bound](void* h) {
        bound = h;
        return ::dlsym(h, "dlopen") != nullptr;
      },
      &tried);
  ASSERT_NE(handle, nullptr);
  EXPECT_EQ(handle, bound);
  EXPECT_EQ(tried, "\n  " + missing + " (no such file)");  // stopped at the first good one
}

}  // namespace
}  // namespace csgrt

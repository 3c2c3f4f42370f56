#include "render/modules/module_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace csgrt {

namespace fs = std::filesystem;

std::vector<std::string> ModuleCandidates(const char* envVariable, const char* moduleFile,
                                          const char* buildPath) {
  if (const char* env = std::getenv(envVariable); env && *env) return {env};
  std::vector<std::string> out;
  if (!buildPath) return out;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path bin = exe.parent_path();
    out.push_back((bin / CSGRT_MODULE_DIR_FROM_BIN / moduleFile).lexically_normal().string());
    out.push_back((bin / moduleFile).string());
  }
  out.push_back(buildPath);
  return out;
}

void* LoadModule(const std::vector<std::string>& candidates, int dlopenFlags,
                 const ModuleBinder& bind, std::string* tried) {
  for (const std::string& path : candidates) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      *tried += "\n  " + path + " (no such file)";
      continue;
    }
    void* handle = ::dlopen(path.c_str(), dlopenFlags);
    if (!handle) {
      *tried += "\n  " + path + " (" + ::dlerror() + ")";
      continue;
    }
    if (!bind(handle)) {
      *tried += "\n  " + path + " (built for another version of csgrt)";
      ::dlclose(handle);
      continue;
    }
    return handle;
  }
  return nullptr;
}

}  // namespace csgrt

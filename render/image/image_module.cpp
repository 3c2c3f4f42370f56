#include "render/image/image_module.h"

#include <dlfcn.h>

#include <future>
#include <mutex>
#include <stdexcept>

#include "render/modules/module_loader.h"

namespace csgrt {

namespace {

constexpr const char* kModuleFile = "libcsgrt_oiio.so";

struct LoadResult {
  ImageModule module;
  std::string error;  // empty when module is usable
};

LoadResult Load() {
  LoadResult r;
  std::string tried;
  const auto bind = [&r](void* handle) {
    auto abi = reinterpret_cast<CsgrtImageAbiFn>(::dlsym(handle, "csgrt_image_abi"));
    ImageModule& m = r.module;
    m.encode = reinterpret_cast<CsgrtImageEncodeFn>(::dlsym(handle, "csgrt_image_encode"));
    m.freeBytes =
        reinterpret_cast<CsgrtImageFreeBytesFn>(::dlsym(handle, "csgrt_image_free_bytes"));
    m.read = reinterpret_cast<CsgrtImageReadFn>(::dlsym(handle, "csgrt_image_read"));
    m.free = reinterpret_cast<CsgrtImageFreeFn>(::dlsym(handle, "csgrt_image_free"));
    m.readRgba8 =
        reinterpret_cast<CsgrtImageReadRgba8Fn>(::dlsym(handle, "csgrt_image_read_rgba8"));
    if (abi && abi() == CSGRT_IMAGE_MODULE_ABI && m.encode && m.freeBytes && m.read && m.free &&
        m.readRgba8)
      return true;
    m = {};
    return false;
  };
  // Lazy binding: of the ~260 libraries only the few functions a write calls get resolved.
  // Local: their symbols stay out of csgrt's own scope.
  if (LoadModule(ImageModuleCandidates(), RTLD_LAZY | RTLD_LOCAL, bind, &tried)) return r;
  r.error = std::string("cannot load csgrt's image module ") + kModuleFile +
            " (it reads and writes images through OpenImageIO); looked for:" + tried;
  return r;
}

std::once_flag g_started;
std::shared_future<LoadResult> g_load;

}  // namespace

std::vector<std::string> ImageModuleCandidates() {
  return ModuleCandidates("CSGRT_IMAGE_MODULE", kModuleFile, CSGRT_MODULE_BUILD_PATH);
}

void PreloadImageModule() {
  std::call_once(g_started, [] { g_load = std::async(std::launch::async, Load).share(); });
}

const ImageModule& GetImageModule() {
  std::call_once(g_started, [] { g_load = std::async(std::launch::deferred, Load).share(); });
  // A copy per caller: threads may share a state, not a shared_future object.
  const std::shared_future<LoadResult> load = g_load;
  const LoadResult& r = load.get();
  if (!r.error.empty()) throw std::runtime_error(r.error);
  return r.module;
}

}  // namespace csgrt

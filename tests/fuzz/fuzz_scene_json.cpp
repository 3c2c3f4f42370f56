// libFuzzer harness: the JSON scene reader (render/readers/scene_json.h), then compile and rays.
#include "csg/base/input_error.h"
#include "render/readers/scene_json.h"
#include "tests/fuzz/reader_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace csgrt;
  const std::string text(reinterpret_cast<const char*>(data), size);
  LoadOptions options;
  options.limits = fuzz::FuzzLimits();
  try {
    const Scene scene = ReadJsonScene(text, fuzz::kFuzzScenePath, options);
    fuzz::CompileAndShoot(scene);
  } catch (const InputError&) {
    // The expected outcome for bad input.
  }
  return 0;
}

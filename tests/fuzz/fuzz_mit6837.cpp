// libFuzzer harness: the MIT 6.837 scene reader (render/readers/mit6837.h), then compile and rays.
#include "csg/base/input_error.h"
#include "render/readers/mit6837.h"
#include "tests/fuzz/reader_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace csgrt;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)LooksLikeMit6837(text);
    const Scene scene = ReadMit6837Scene(text, fuzz::kFuzzScenePath, fuzz::FuzzLimits());
    fuzz::CompileAndShoot(scene);
  } catch (const InputError&) {
  }
  return 0;
}

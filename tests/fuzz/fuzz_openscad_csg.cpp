// libFuzzer harness: the OpenSCAD .csg reader (render/readers/openscad_csg.h), exact quadrics or
// OpenSCAD's tessellation by the first byte, then compile and rays.
#include "csg/base/input_error.h"
#include "render/readers/openscad_csg.h"
#include "tests/fuzz/reader_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace csgrt;
  if (size == 0) return 0;
  const OpenScadFacets facets = data[0] & 1 ? OpenScadFacets::kOpenScad : OpenScadFacets::kExact;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const Scene scene = ReadOpenScadCsg(text, fuzz::kFuzzScenePath, facets, fuzz::FuzzLimits());
    fuzz::CompileAndShoot(scene);
  } catch (const InputError&) {
  }
  return 0;
}

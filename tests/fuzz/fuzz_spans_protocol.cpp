// libFuzzer harness: the ray protocol of `csgrt spans` (render/readers/spans_protocol.h) on a fixed
// scene (a box minus a sphere, united with a torus and a half-space). Every answer line it
// writes is read back: "N" and then 2N numbers, sorted, disjoint, never NaN.
#include <cstdlib>
#include <memory>

#include "csg/base/input_error.h"
#include "csg/node.h"
#include "primitives/box.h"
#include "primitives/halfspace.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"
#include "render/readers/spans_protocol.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

const csgrt::CsgTree& Tree() {
  using namespace csgrt;
  static const CsgTree tree = [] {
    NodePtr cut =
        MakeDifference(Nodes(MakePrimitive(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1))),
                             MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 0), 1.3))));
    NodePtr all = MakeUnion(
        Nodes(std::move(cut),
              MakePrimitive(std::make_shared<Torus>(Vec3(3, 0, 0), Vec3(0, 0, 1), 1, 0.25)),
              MakePrimitive(std::make_shared<HalfSpace>(Vec3(0, 0, 1), -5))));
    return CsgTree(*all);
  }();
  return tree;
}

void CheckAnswers(const std::string& out) {
  size_t pos = 0;
  while (pos < out.size()) {
    const size_t end = out.find('\n', pos);
    if (end == std::string::npos) csgrt::fuzz::Fail("answer without a newline");
    const std::string line = out.substr(pos, end - pos);
    pos = end + 1;
    const char* p = line.c_str();
    char* next;
    const long n = std::strtol(p, &next, 10);
    if (next == p || n < 0) csgrt::fuzz::Fail("answer does not start with a count: " + line);
    p = next;
    double prev = -csgrt::kInf;
    for (long i = 0; i < 2 * n; ++i) {
      const double t = std::strtod(p, &next);
      if (next == p) csgrt::fuzz::Fail("answer has fewer than 2N numbers: " + line);
      p = next;
      if (std::isnan(t)) csgrt::fuzz::Fail("NaN in answer: " + line);
      // Strictly increasing, except that -inf may open and +inf may close.
      if (i > 0 && !(prev < t)) csgrt::fuzz::Fail("answer not sorted and disjoint: " + line);
      prev = t;
    }
    while (*p == ' ') ++p;
    if (*p != 0) csgrt::fuzz::Fail("trailing text in answer: " + line);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace csgrt;
  if (size == 0) return 0;
  // The first byte picks the t-window: the default [0, inf) or the whole line.
  const TRange range = data[0] & 1 ? TRange{-kInf, kInf} : TRange{0, kInf};
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  SpansProtocol protocol(Tree(), range, "<stdin>");
  std::string out;
  size_t line = 1, pos = 0;
  try {
    // Line by line, as Run() does, so the answers before a bad line are checked too.
    while (pos <= text.size()) {
      const size_t end = std::min(text.find('\n', pos), text.size());
      protocol.AnswerLine(text.substr(pos, end - pos), line++, out);
      pos = end + 1;
    }
  } catch (const InputError& e) {
    if (e.line() != static_cast<int>(line - 1))
      fuzz::Fail("error on the wrong line: " + std::string(e.what()));
  }
  CheckAnswers(out);
  return 0;
}

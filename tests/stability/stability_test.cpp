// Every stability case as its own test, asserting its bound. A known failure (a case csgrt
// cannot meet yet) asserts the opposite -- that the observed error is still above the bound --
// so it keeps running and is reported, and a fix makes the test fail until the known_failure
// flag is removed (strict expected failure rather than GTEST_SKIP, which would hide a fix).
#include <gtest/gtest.h>

#include "csg/stability/stability.h"

namespace csgrt {
namespace {

class Stability : public ::testing::TestWithParam<size_t> {};

TEST_P(Stability, MeetsBound) {
  const StabilityCase& c = StabilityCases()[GetParam()];
  const StabilityResult r = RunStabilityCase(c);
  RecordProperty("observed", std::to_string(r.observed));
  RecordProperty("bound", std::to_string(r.bound));
  if (c.knownFailure) {
    EXPECT_FALSE(r.pass) << c.name << " is marked as a known failure but now meets its bound ("
                         << r.observed << " <= " << r.bound << "): remove knownFailure. " << r.note;
    std::printf("[ KNOWN FAILURE ] %s: observed %g, bound %g (%s)\n", c.name.c_str(), r.observed,
                r.bound, r.note.c_str());
    return;
  }
  EXPECT_LE(r.observed, r.bound) << c.quantity << "\n" << r.note;
}

std::string CaseName(const ::testing::TestParamInfo<size_t>& info) {
  std::string n = StabilityCases()[info.param].name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Cases, Stability, ::testing::Range<size_t>(0, StabilityCases().size()),
                         CaseName);

TEST(StabilitySuite, HasAtLeast25NamedCases) { EXPECT_GE(StabilityCases().size(), 25u); }

}  // namespace
}  // namespace csgrt

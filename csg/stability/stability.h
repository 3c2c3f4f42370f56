// The numerical stability suite: named stress cases, each with an expected answer
// derived independently of csgrt (closed form, or a __float128 evaluation), a stated bound, the
// observed error and pass/fail. `csgrt stability` prints it; tests/stability runs each case as
// its own GoogleTest.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace csgrt {

// What a case measured: observed error (or count) against its bound. pass = observed <= bound
// (NaN never passes).
struct StabilityMeasurement {
  double observed = 0;
  double bound = 0;
  std::string detail;  // the worst instance, or what was counted
};

struct StabilityCase {
  std::string name;
  std::string group;     // sphere, box, csg, cylinder, torus, mesh, scene, tree, badnum
  std::string quantity;  // what is measured, with its unit
  std::function<StabilityMeasurement()> run;
  // A case csgrt cannot meet yet: it still runs, and its test asserts the error is still above
  // the bound, so a fix shows up (and the flag must then be removed).
  bool knownFailure = false;
  std::string note;  // why it fails, or a remark shown in the report
  // Run in a child process, so a crash (e.g. a stack overflow in a deep tree) is reported as a
  // failed case with the signal, not the end of the report.
  bool isolate = false;
};

struct StabilityResult {
  std::string name, group, quantity;
  double observed = 0, bound = 0;
  bool pass = false;
  bool knownFailure = false;
  std::string note;    // the case's note, then the measurement's detail
  double seconds = 0;  // wall time of the case
};

struct StabilityOptions {
  std::string filter;  // ECMAScript regex matched (search) against case names; empty = all
};

// Every case, in report order. Built once.
const std::vector<StabilityCase>& StabilityCases();
StabilityResult RunStabilityCase(const StabilityCase& c);
// Runs the cases whose names match options.filter (throws std::regex_error on a bad regex).
std::vector<StabilityResult> RunStabilitySuite(const StabilityOptions& options = {});

// The report: a fixed-width table, and the same rows as CSV.
std::string FormatStabilityTable(const std::vector<StabilityResult>& results);
void WriteStabilityCsv(const std::vector<StabilityResult>& results, std::ostream& out);
// Markdown table (examples/stability.md).
std::string FormatStabilityMarkdown(const std::vector<StabilityResult>& results);

}  // namespace csgrt

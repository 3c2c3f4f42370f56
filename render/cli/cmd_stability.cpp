// csgrt stability [--csv FILE] [--filter REGEX] [--markdown FILE]: runs the numerical stability
// suite (csg/stability) and prints one row per case. Exit 0 when every case meets its bound or
// is a known failure still failing, 1 otherwise, 2 on bad options.
#include <cstdio>
#include <memory>
#include <regex>

#include "csg/base/input_error.h"
#include "csg/base/output_file.h"
#include "csg/stability/stability.h"
#include "render/cli/cli.h"

namespace csgrt::cli {

Command AddStabilityCommand(CLI::App& app) {
  CLI::App* sub =
      app.add_subcommand("stability",
                         "run the numerical stability suite: one row per stress case with its "
                         "measured error, bound and pass/fail");
  auto csv = std::make_shared<std::string>();
  auto markdown = std::make_shared<std::string>();
  auto filter = std::make_shared<std::string>();
  sub->add_option("--csv", *csv, "also write the rows to this CSV file");
  sub->add_option("--markdown", *markdown, "also write the table as Markdown to this file");
  sub->add_option("--filter", *filter, "run only the cases whose names match this regex");
  return {sub, [csv, markdown, filter] {
            StabilityOptions options;
            options.filter = *filter;
            std::vector<StabilityResult> results;
            try {
              results = RunStabilitySuite(options);
            } catch (const std::regex_error& e) {
              throw InputError("--filter", 0, 0, "not a valid regular expression: " + *filter);
            }
            if (results.empty()) throw InputError("--filter", 0, 0, "no case matches " + *filter);
            std::fputs(FormatStabilityTable(results).c_str(), stdout);
            if (!csv->empty())
              WriteFileAtomically(*csv, [&](std::ostream& f) { WriteStabilityCsv(results, f); });
            if (!markdown->empty())
              WriteFileAtomically(*markdown, FormatStabilityMarkdown(results));
            for (const StabilityResult& r : results)
              if (r.pass == r.knownFailure) return 1;  // unexpected failure, or a fixed known one
            return 0;
          }};
}

}  // namespace csgrt::cli

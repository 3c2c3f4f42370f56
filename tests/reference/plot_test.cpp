// The plot of `csgrt check` goes through the one output path: it replaces the earlier plot only
// when the script drew one, and a failed drawing (here a file-size limit) is an error that
// names the file and leaves the earlier plot and no temporary file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "csg/reference/check.h"
#include "tests/csg/output_failures.h"
#include "tests/csg/read_back.h"

namespace csgrt::reference {
namespace {

namespace fs = std::filesystem;
using csgrt::testing::Listing;
using csgrt::testing::Slurp;

bool HaveMatplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

class Plot : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
    dir_ = fs::path(CSGRT_BINARY_DIR) / "test-out" / "plot" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    csv_ = dir_ / "check.csv";
    std::ofstream(csv_) << "method,level,facets,seconds,rays,max_error_vs_analytic,"
                           "mean_symdiff_vs_analytic\n"
                           "csgrt-analytic,,0,0.01,100,0,0\n"
                           "nef,0,96,0.5,100,0.1,0.05\n"
                           "nef,1,384,2,100,0.02,0.01\n"
                           "csgrt-polyhedral,0,96,0.02,100,0.1,0.05\n"
                           "csgrt-polyhedral,1,384,0.03,100,0.02,0.01\n";
    png_ = dir_ / "check.png";
    std::ofstream(png_, std::ios::binary) << "an earlier plot";
  }
  fs::path dir_, csv_, png_;
};

TEST_F(Plot, ReplacesTheEarlierPlot) {
  DrawPlot(csv_.string(), png_.string());
  EXPECT_EQ(Slurp(png_).substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(Listing(dir_), (std::vector<std::string>{"check.csv", "check.png"}));
}

TEST_F(Plot, AFailedDrawingKeepsTheEarlierPlot) {
  std::string error = "no error";
  {
    csgrt::testing::FileSizeLimit limit(4096);  // inherited by the script
    try {
      DrawPlot(csv_.string(), png_.string());
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  EXPECT_NE(error.find(png_.string() + ": "), std::string::npos) << error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;  // Python's words
  EXPECT_NE(error.find("nothing was changed"), std::string::npos) << error;
  EXPECT_EQ(Slurp(png_), "an earlier plot");
  EXPECT_EQ(Listing(dir_), (std::vector<std::string>{"check.csv", "check.png"}));
  // The same through the form that reports instead of throwing.
  {
    csgrt::testing::FileSizeLimit limit(4096);
    error.clear();
    EXPECT_FALSE(WritePlot(csv_.string(), png_.string(), &error));
  }
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_EQ(Slurp(png_), "an earlier plot");
}

TEST_F(Plot, ABadCsvIsAnErrorAndLeavesNothing) {
  fs::remove(png_);
  EXPECT_THROW(DrawPlot((dir_ / "no-such.csv").string(), png_.string()), std::runtime_error);
  EXPECT_EQ(Listing(dir_), std::vector<std::string>{"check.csv"});
}

}  // namespace
}  // namespace csgrt::reference

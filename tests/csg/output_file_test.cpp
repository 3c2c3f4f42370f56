// The one output path (csg/base/output_file.h): a finished file replaces the target by rename;
// a file-size limit or a full disk fails with the cause named, the earlier file byte for byte
// as it was, and no temporary file left.
#include "csg/base/output_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "csg/output_failures.h"
#include "csg/read_back.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using testing::FileSizeLimit;
using testing::Listing;
using testing::Slurp;
using testing::SmallTmpfs;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::path(CSGRT_BINARY_DIR) / "test-out" / "output_file" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void Put(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// Bytes that are not all alike, so a truncated or shifted copy cannot pass for the original.
std::string Pattern(size_t n, unsigned seed) {
  std::string s(n, '\0');
  for (size_t i = 0; i < n; ++i) s[i] = static_cast<char>((i * 131 + seed * 7 + (i >> 9)) & 0xff);
  return s;
}

// The exception WriteFileAtomically throws, or a default one (error 0, empty what) if none.
struct Caught {
  int error = -1;
  std::string what;
};
template <class F>
Caught CatchOutputError(F&& f) {
  Caught c;
  try {
    f();
  } catch (const OutputError& e) {
    c.error = e.error();
    c.what = e.what();
  }
  return c;
}

TEST(OutputFile, ReplacesTheTargetByRename) {
  const fs::path d = FreshDir("replace");
  const fs::path out = d / "data.csv";
  Put(out, "old");
  // A second name for the old file: a rename leaves it holding the old bytes.
  fs::create_hard_link(out, d / "old-link");
  const std::string bytes = Pattern(100000, 1);
  WriteFileAtomically(out.string(), bytes);
  EXPECT_EQ(Slurp(out), bytes);
  EXPECT_EQ(Slurp(d / "old-link"), "old");
  EXPECT_EQ(Listing(d), (std::vector<std::string>{"data.csv", "old-link"}));
  // A file that did not exist, through the streaming form.
  WriteFileAtomically((d / "table.md").string(), [](std::ostream& f) {
    for (int i = 0; i < 20000; ++i) f << "row " << i << "\n";
  });
  const std::string md = Slurp(d / "table.md");
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 20000);
  EXPECT_EQ(md.substr(md.size() - 10), "row 19999\n");
}

TEST(OutputFile, TheTemporaryIsHiddenBesideTheTargetUntilCommit) {
  const fs::path d = FreshDir("temp");
  const fs::path out = d / "a.txt";
  Put(out, "earlier");
  {
    AtomicFile f(out.string());
    EXPECT_EQ(fs::path(f.tempPath()).parent_path(), d);
    EXPECT_EQ(fs::path(f.tempPath()).filename().string().rfind(".csgrt-", 0), 0u);
    EXPECT_EQ(fs::path(f.tempPath()).extension(), ".txt");  // a program picking a type by it
    EXPECT_STREQ(LiveTempPath(), f.tempPath().c_str());
    f.Write("new");
    EXPECT_EQ(Slurp(out), "earlier");
    f.Commit();
    EXPECT_FALSE(f.live());
    EXPECT_EQ(LiveTempPath(), nullptr);
  }
  EXPECT_EQ(Slurp(out), "new");
  {
    AtomicFile f(out.string());
    f.Write("abandoned");
  }
  EXPECT_EQ(Slurp(out), "new");
  EXPECT_EQ(Listing(d), std::vector<std::string>{"a.txt"});
}

TEST(OutputFile, SignalHandlersSeeAndRemoveEveryLiveTemporary) {
  const fs::path d = FreshDir("signal");
  AtomicFile a((d / "a.csv").string());
  AtomicFile b((d / "a.png").string());
  // Two files for one target in one process get two temporary files.
  AtomicFile c((d / "a.csv").string());
  EXPECT_NE(a.tempPath(), c.tempPath());
  EXPECT_NE(LiveTempPath(), nullptr);
  EXPECT_EQ(Listing(d).size(), 3u);
  RemoveLiveTempFiles();
  EXPECT_TRUE(Listing(d).empty());
  a.Discard();
  b.Discard();
  c.Discard();
  EXPECT_EQ(LiveTempPath(), nullptr);
}

TEST(OutputFile, AnotherProgramMayWriteTheTemporaryByName) {
  const fs::path d = FreshDir("byname");
  const fs::path out = d / "plot.png";
  Put(out, "earlier");
  AtomicFile f(out.string());
  f.ReleaseDescriptor();
  Put(f.tempPath(), "written by someone else");
  f.Commit();
  EXPECT_EQ(Slurp(out), "written by someone else");
  EXPECT_EQ(Listing(d), std::vector<std::string>{"plot.png"});
}

TEST(OutputFile, BadTargetsFailBeforeAnyWork) {
  const fs::path d = FreshDir("bad");
  Caught c = CatchOutputError([&] { AtomicFile f((d / "missing" / "x.csv").string()); });
  EXPECT_NE(c.what.find("x.csv: the output folder"), std::string::npos) << c.what;
  EXPECT_NE(c.what.find("does not exist"), std::string::npos) << c.what;
  fs::create_directories(d / "dir.csv");
  c = CatchOutputError([&] { AtomicFile f((d / "dir.csv").string()); });
  EXPECT_NE(c.what.find("is a folder"), std::string::npos) << c.what;
  EXPECT_EQ(Listing(d), std::vector<std::string>{"dir.csv"});
}

TEST(OutputFile, ErrnoInWords) {
  EXPECT_EQ(DescribeOutputErrno(ENOSPC), "disk full");
  EXPECT_EQ(DescribeOutputErrno(EFBIG), "file too large (file-size limit)");
  EXPECT_EQ(DescribeOutputErrno(EDQUOT), "disk quota exceeded");
  EXPECT_EQ(DescribeOutputErrno(EACCES), "Permission denied");
}

// Both forms under a file-size limit far below the file: EFBIG mid-file, the earlier file kept.
TEST(OutputFile, AFileSizeLimitKeepsTheEarlierFile) {
  const fs::path d = FreshDir("fsize");
  const fs::path out = d / "data.csv";
  const std::string earlier = Pattern(3000, 2);
  Put(out, earlier);
  const std::string bytes = Pattern(200000, 3);
  Caught whole, streamed;
  {
    FileSizeLimit limit(16384);
    ASSERT_TRUE(limit.ok());
    whole = CatchOutputError([&] { WriteFileAtomically(out.string(), bytes); });
    streamed = CatchOutputError([&] {
      WriteFileAtomically(out.string(), [&](std::ostream& f) {
        for (int i = 0; i < 100000; ++i) f << "a line of the table " << i << "\n";
      });
    });
  }
  for (const Caught& c : {whole, streamed}) {
    EXPECT_EQ(c.error, EFBIG) << c.what;
    EXPECT_NE(c.what.find(out.string() + ": cannot write: file too large (file-size limit)"),
              std::string::npos)
        << c.what;
  }
  EXPECT_EQ(Slurp(out), earlier);
  EXPECT_EQ(Listing(d), std::vector<std::string>{"data.csv"});
  // Within the limit the same write goes through.
  {
    FileSizeLimit limit(bytes.size());
    WriteFileAtomically(out.string(), bytes);
  }
  EXPECT_EQ(Slurp(out), bytes);
}

TEST(OutputFile, AnExceptionWhileStreamingWritesNothing) {
  const fs::path d = FreshDir("throws");
  const fs::path out = d / "data.csv";
  Put(out, "earlier");
  EXPECT_THROW(WriteFileAtomically(out.string(),
                                   [](std::ostream& f) {
                                     f << "half a table";
                                     throw std::runtime_error("the data ran out");
                                   }),
               std::runtime_error);
  EXPECT_EQ(Slurp(out), "earlier");
  EXPECT_EQ(Listing(d), std::vector<std::string>{"data.csv"});
}

// A real full disk: a 64 KiB tmpfs (root only, as CI runs).
TEST(OutputFile, AFullDiskKeepsTheEarlierFile) {
  const fs::path d = FreshDir("full");
  SmallTmpfs disk(d / "disk", "64k");
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const fs::path out = d / "disk" / "data.csv";
  const std::string earlier = Pattern(5000, 4);
  Put(out, earlier);
  const Caught c = CatchOutputError([&] { WriteFileAtomically(out.string(), Pattern(300000, 5)); });
  EXPECT_EQ(c.error, ENOSPC) << c.what;
  EXPECT_NE(c.what.find(out.string() + ": cannot write: disk full; nothing was changed"),
            std::string::npos)
      << c.what;
  EXPECT_EQ(Slurp(out), earlier);
  EXPECT_EQ(Listing(d / "disk"), std::vector<std::string>{"data.csv"});
}

}  // namespace
}  // namespace csgrt

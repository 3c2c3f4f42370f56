#include "csg/base/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <ostream>
#include <streambuf>
#include <vector>

namespace csgrt {

namespace fs = std::filesystem;

namespace {

// The live temporary files, for signal handlers: a slot is claimed (kFilling) before its path is
// copied in and published (kLive) after, so a handler never reads a half-copied path.
constexpr int kSlots = 16;
constexpr size_t kMaxPath = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };
std::atomic<int> g_slotState[kSlots];
char g_slotPath[kSlots][kMaxPath];

int ListTemp(const std::string& path) {
  if (path.size() >= kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slotState[i].compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slotPath[i], path.c_str(), path.size() + 1);
      g_slotState[i].store(kLive);
      return i;
    }
  }
  return -1;  // more files at once than slots: only a signal would leave this one behind
}

void UnlistTemp(int slot) {
  if (slot < 0) return;
  g_slotState[slot].store(kFilling);
  g_slotPath[slot][0] = 0;
  g_slotState[slot].store(kFree);
}

std::string FolderOf(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

}  // namespace

std::string DescribeOutputErrno(int err) {
  switch (err) {
    case ENOSPC:
      return "disk full";
    case EFBIG:
      return "file too large (file-size limit)";
    case EDQUOT:
      return "disk quota exceeded";
    default: {
      char buf[256];
      return ::strerror_r(err, buf, sizeof buf);  // GNU: returns the message
    }
  }
}

OutputError::OutputError(const std::string& path, const std::string& action, int err,
                         const std::string& note)
    : std::runtime_error(path + ": " + action + (err ? ": " + DescribeOutputErrno(err) : "") +
                         note),
      path_(path),
      error_(err) {}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const fs::path p(path_);
  const std::string dir = FolderOf(p);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw OutputError(path_, "the output folder " + dir + " does not exist", 0);
  if (fs::is_directory(p, ec)) throw OutputError(path_, "is a folder", 0);
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError(path_, "the output folder " + dir + " is not writable", 0);
  // A hidden name beside the target, keeping its extension: the same file system, so the
  // rename is atomic. The pid keeps concurrent runs apart; the counter, a leftover of a
  // crashed run whose pid came round again, or two files for one target in this process.
  const std::string name = p.filename().string();
  const std::string pid = std::to_string(::getpid());
  for (int n = 0;; ++n) {
    const std::string base =
        ".csgrt-" + pid + (n ? "." + std::to_string(n) : std::string()) + "-" + name;
    temp_ = (fs::path(dir) / base).string();
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ >= 0) break;
    if (errno != EEXIST || n == 100)
      throw OutputError(path_, "cannot create a file in " + dir, errno);
  }
  live_ = true;
  slot_ = ListTemp(temp_);
}

AtomicFile::~AtomicFile() { Discard(); }

void AtomicFile::Discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!live_) return;
  UnlistTemp(slot_);
  slot_ = -1;
  ::unlink(temp_.c_str());
  live_ = false;
}

void AtomicFile::Fail(const std::string& action, int err) {
  Discard();
  throw OutputError(path_, action, err, "; nothing was changed");
}

void AtomicFile::ReleaseDescriptor() {
  if (fd_ >= 0 && ::close(fd_) != 0) Fail("cannot close", errno);
  fd_ = -1;
}

void AtomicFile::Write(const void* data, size_t n) {
  if (!live_) throw std::logic_error(path_ + ": AtomicFile::Write after Commit or Discard");
  if (fd_ < 0) throw std::logic_error(path_ + ": AtomicFile::Write after ReleaseDescriptor");
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0 && errno == EINTR) continue;
    // A short write is retried: the next call reports why (ENOSPC, EFBIG, EIO).
    if (w < 0) Fail("cannot write", errno);
    if (w == 0) Fail("cannot write", EIO);
    p += w;
    n -= static_cast<size_t>(w);
  }
}

void AtomicFile::Commit() {
  if (!live_) throw std::logic_error(path_ + ": AtomicFile::Commit after Commit or Discard");
  if (fd_ < 0) {
    // Written by another program: reopen it to sync what it wrote.
    fd_ = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) Fail("cannot open the finished temporary file", errno);
  }
  // Some file systems report a full disk only when the data reach it: at fsync or close.
  if (::fsync(fd_) != 0) Fail("cannot sync", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) Fail("cannot close", errno);
  if (::rename(temp_.c_str(), path_.c_str()) != 0)
    Fail("cannot rename the finished file over it", errno);
  UnlistTemp(slot_);
  slot_ = -1;
  live_ = false;
  // The rename itself is durable only once the folder is synced. Some file systems cannot sync
  // a folder (EINVAL): the rename is then as durable as they make it.
  const int dirFd = ::open(FolderOf(fs::path(path_)).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dirFd < 0)
    throw OutputError(path_, "written, but its folder cannot be opened to sync", errno);
  const int synced = ::fsync(dirFd);
  const int err = errno;
  ::close(dirFd);
  if (synced != 0 && err != EINVAL && err != ENOTSUP)
    throw OutputError(path_, "written, but its folder cannot be synced", err);
}

namespace {

// Buffers stream output into an AtomicFile; a failed write is kept and rethrown after the
// stream is done (iostreams would otherwise swallow it into badbit).
class AtomicFileBuf : public std::streambuf {
 public:
  explicit AtomicFileBuf(AtomicFile* f) : f_(f), buf_(1 << 16) {
    setp(buf_.data(), buf_.data() + buf_.size());
  }
  std::exception_ptr error;

 protected:
  int_type overflow(int_type ch) override {
    if (!Flush()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return Flush() ? 0 : -1; }

 private:
  bool Flush() {
    if (error) return false;
    try {
      f_->Write(pbase(), static_cast<size_t>(pptr() - pbase()));
    } catch (...) {
      error = std::current_exception();
      return false;
    }
    setp(buf_.data(), buf_.data() + buf_.size());
    return true;
  }

  AtomicFile* f_;
  std::vector<char> buf_;
};

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicFile f(path);
  f.Write(bytes);
  f.Commit();
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& emit) {
  AtomicFile f(path);
  AtomicFileBuf buf(&f);
  std::ostream out(&buf);
  emit(out);
  out.flush();
  if (buf.error) std::rethrow_exception(buf.error);
  if (!out) throw OutputError(path, "the text could not be formatted; nothing was changed", 0);
  f.Commit();
}

const char* LiveTempPath() {
  for (int i = 0; i < kSlots; ++i)
    if (g_slotState[i].load() == kLive) return g_slotPath[i];
  return nullptr;
}

void RemoveLiveTempFiles() {
  for (int i = 0; i < kSlots; ++i)
    if (g_slotState[i].load() == kLive) ::unlink(g_slotPath[i]);
}

}  // namespace csgrt

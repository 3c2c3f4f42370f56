// Ways to make file writes fail without a full disk of the machine's own: a file-size limit
// (any user) and a small tmpfs (root only). Shared by the writer's, the images' and the
// command's tests.
#pragma once

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <string>

namespace csgrt::testing {

// Lowers this process's soft RLIMIT_FSIZE to bytes while alive, with SIGXFSZ ignored, so that a
// write past the limit fails with EFBIG instead of killing the process. Print nothing while one
// is alive: a test log redirected to a file is subject to it too.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &old_);
    oldHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lowered = old_;
    lowered.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &lowered) == 0;
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, oldHandler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  bool ok() const { return ok_; }

  // For a child between fork and exec: the limit and the ignored signal survive the exec.
  static void ApplyInChild(rlim_t bytes) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit r{};
    ::getrlimit(RLIMIT_FSIZE, &r);
    r.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &r);
  }

 private:
  rlimit old_{};
  void (*oldHandler_)(int) = SIG_DFL;
  bool ok_ = false;
};

// A tmpfs of `size` (mount's syntax: "64k") at dir while alive. Needs root and a kernel that
// lets this process mount; ok() says whether it is mounted.
class SmallTmpfs {
 public:
  SmallTmpfs(const std::filesystem::path& dir, const std::string& size) : dir_(dir) {
    std::filesystem::create_directories(dir_);
    ok_ = ::geteuid() == 0 &&
          ::mount("tmpfs", dir_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~SmallTmpfs() {
    if (ok_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  bool ok() const { return ok_; }

 private:
  std::filesystem::path dir_;
  bool ok_ = false;
};

// Fills dir's file system with a file named name until at most `leave` bytes stay free.
inline void FillUntilFree(const std::filesystem::path& dir, const std::string& name,
                          unsigned long leave) {
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) return;
  const unsigned long freeBytes = st.f_bavail * st.f_frsize;
  if (freeBytes <= leave) return;
  const int fd = ::open((dir / name).c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  const std::string block(4096, 'f');
  for (unsigned long left = freeBytes - leave; left > 0;) {
    const ssize_t w = ::write(fd, block.data(), std::min<unsigned long>(left, block.size()));
    if (w <= 0) break;
    left -= static_cast<unsigned long>(w);
  }
  ::close(fd);
}

}  // namespace csgrt::testing

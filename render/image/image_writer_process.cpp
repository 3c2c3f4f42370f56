#include "render/image/image_writer_process.h"

#include <poll.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "csg/base/output_file.h"
#include "render/image/image_module.h"

namespace csgrt {

namespace {

// The request: this header, then the strings it measures; the pixels are in the shared memory
// file both processes hold (no copy through the socket).
struct RequestHeader {
  int32_t width, height, channels, isFloat, jpegQuality, pngCompressionLevel;
  uint32_t formatSize, colorSpaceSize, channelNameSize;
  int32_t hasChannelName;
  uint64_t pixelBytes;
};

enum ReplyStatus : int32_t { kEncoded = 1, kEncodeFailed = 0, kModuleMissing = 2 };

// The writer sends this byte once it has tried to load the module, then, for the request, the
// reply: this header, the message and the encoded file.
constexpr char kReady = 'R';
struct ReplyHeader {
  int32_t status;
  uint32_t messageSize;
  int64_t peakKb;
  uint64_t fileBytes;
};

enum class Transfer { kDone, kCancelled, kBroken };

// Moves n bytes through the socket in short polls, so that the parent notices an interrupt
// (cancel) while the writer is still loading or writing; the writer passes no cancel.
Transfer Move(int fd, bool sending, char* p, size_t n, const std::atomic<bool>* cancel) {
  while (n > 0) {
    if (cancel && cancel->load()) return Transfer::kCancelled;
    pollfd pfd{fd, static_cast<short>(sending ? POLLOUT : POLLIN), 0};
    const int ready = ::poll(&pfd, 1, 50);
    if (ready < 0 && errno != EINTR) return Transfer::kBroken;
    if (ready <= 0) continue;
    const ssize_t moved =
        sending ? ::send(fd, p, n, MSG_NOSIGNAL | MSG_DONTWAIT) : ::recv(fd, p, n, MSG_DONTWAIT);
    if (moved < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    if (moved <= 0) return Transfer::kBroken;
    p += moved;
    n -= static_cast<size_t>(moved);
  }
  return Transfer::kDone;
}

Transfer Send(int fd, const void* data, size_t n, const std::atomic<bool>* cancel = nullptr) {
  return Move(fd, true, const_cast<char*>(static_cast<const char*>(data)), n, cancel);
}

Transfer Receive(int fd, void* data, size_t n, const std::atomic<bool>* cancel = nullptr) {
  return Move(fd, false, static_cast<char*>(data), n, cancel);
}

[[noreturn]] void WriterMain(int fd, int pixelsFd, pid_t parent) {
  // The parent decides what an interrupt means; the writer dies with it.
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_DFL);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(0);

  const ImageModule* module = nullptr;
  std::string loadError;
  try {
    module = &GetImageModule();
  } catch (const std::exception& e) {
    loadError = e.what();
  }
  if (Send(fd, &kReady, 1) != Transfer::kDone) ::_exit(0);

  RequestHeader h{};
  if (Receive(fd, &h, sizeof h) != Transfer::kDone) ::_exit(0);  // the render ended, no image
  std::string format(h.formatSize, '\0'), colorSpace(h.colorSpaceSize, '\0'),
      channelName(h.channelNameSize, '\0');
  for (std::string* s : {&format, &colorSpace, &channelName})
    if (Receive(fd, s->data(), s->size()) != Transfer::kDone) ::_exit(0);
  void* pixels = ::mmap(nullptr, h.pixelBytes, PROT_READ, MAP_SHARED, pixelsFd, 0);

  ReplyHeader reply{};
  std::string message;
  unsigned char* file = nullptr;
  size_t fileBytes = 0;
  if (!module) {
    reply.status = kModuleMissing;
    message = loadError;
  } else if (pixels == MAP_FAILED) {
    reply.status = kEncodeFailed;
    message = std::string("cannot map the pixels: ") + std::strerror(errno);
  } else {
    CsgrtImageWriteRequest rq{};
    rq.format = format.c_str();
    rq.width = h.width;
    rq.height = h.height;
    rq.channels = h.channels;
    rq.isFloat = h.isFloat;
    rq.pixels = pixels;
    rq.colorSpace = colorSpace.c_str();
    rq.channelName = h.hasChannelName ? channelName.c_str() : nullptr;
    rq.jpegQuality = h.jpegQuality;
    rq.pngCompressionLevel = h.pngCompressionLevel;
    char error[1024] = {0};
    reply.status =
        module->encode(&rq, &file, &fileBytes, error, sizeof error) ? kEncoded : kEncodeFailed;
    message = error;
  }
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  reply.peakKb = ru.ru_maxrss;
  reply.messageSize = static_cast<uint32_t>(message.size());
  reply.fileBytes = reply.status == kEncoded ? fileBytes : 0;
  if (Send(fd, &reply, sizeof reply) == Transfer::kDone &&
      Send(fd, message.data(), message.size()) == Transfer::kDone && reply.fileBytes > 0)
    Send(fd, file, fileBytes);
  ::_exit(0);  // no exit handlers: they belong to the parent
}

std::string DescribeExit(int status) {
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  return "status " + std::to_string(status);
}

}  // namespace

bool ImageWriterProcess::Start() {
  int fds[2];
  const int pixelsFd = ::memfd_create("csgrt-pixels", MFD_CLOEXEC);
  if (pixelsFd < 0) return false;
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    ::close(pixelsFd);
    return false;
  }
  const pid_t parent = ::getpid();
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    ::close(pixelsFd);
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    WriterMain(fds[1], pixelsFd, parent);
  }
  ::close(fds[1]);
  pid_ = pid;
  fd_ = fds[0];
  pixelsFd_ = pixelsFd;
  return true;
}

ImageWriterProcess::~ImageWriterProcess() { Stop(); }

int ImageWriterProcess::Stop() {
  if (fd_ >= 0) ::close(fd_);
  if (pixelsFd_ >= 0) ::close(pixelsFd_);
  fd_ = pixelsFd_ = -1;
  int status = 0;
  if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) != pid_) {
    // Still loading, or done and exiting: nothing of it is needed any more.
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  return status;
}

bool ImageWriterProcess::SharePixels(const void* pixels, size_t n) {
  if (::ftruncate(pixelsFd_, static_cast<off_t>(n)) != 0) return false;
  void* shared = ::mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_SHARED, pixelsFd_, 0);
  if (shared == MAP_FAILED) return false;
  std::memcpy(shared, pixels, n);
  ::munmap(shared, n);
  return true;
}

bool ImageWriterProcess::StillLoading(int waitMs) const {
  if (loaded_.load(std::memory_order_relaxed) || fd_ < 0) return false;
  pollfd pfd{fd_, POLLIN, 0};
  // Readable: the ready byte arrived (or the writer died; Write reports that).
  if (::poll(&pfd, 1, waitMs) > 0) loaded_.store(true, std::memory_order_relaxed);
  return !loaded_.load(std::memory_order_relaxed);
}

bool ImageWriterProcess::Encode(const CsgrtImageWriteRequest& rq, size_t pixelBytes,
                                const std::string& name, const std::atomic<bool>* cancel,
                                std::vector<unsigned char>* bytes) {
  if (pid_ <= 0) throw std::logic_error("ImageWriterProcess::Encode: the writer is not running");
  const auto start = std::chrono::steady_clock::now();
  char ready = 0;
  Transfer t = Receive(fd_, &ready, 1, cancel);
  waited_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (t == Transfer::kDone && ready != kReady) t = Transfer::kBroken;
  const std::string format = rq.format, colorSpace = rq.colorSpace,
                    channelName = rq.channelName ? rq.channelName : "";
  RequestHeader h{};
  h.width = rq.width;
  h.height = rq.height;
  h.channels = rq.channels;
  h.isFloat = rq.isFloat;
  h.jpegQuality = rq.jpegQuality;
  h.pngCompressionLevel = rq.pngCompressionLevel;
  h.formatSize = static_cast<uint32_t>(format.size());
  h.colorSpaceSize = static_cast<uint32_t>(colorSpace.size());
  h.channelNameSize = static_cast<uint32_t>(channelName.size());
  h.hasChannelName = rq.channelName != nullptr;
  h.pixelBytes = pixelBytes;

  // The pixels first: the writer reads them as soon as the request has arrived.
  if (t == Transfer::kDone && !SharePixels(rq.pixels, pixelBytes)) {
    const int err = errno;  // before Stop's calls can change it
    Stop();
    throw WriterUnavailable(name + ": cannot share the pixels with the image writer process: " +
                            DescribeOutputErrno(err));
  }
  if (t == Transfer::kDone) t = Send(fd_, &h, sizeof h, cancel);
  for (const std::string* s : {&format, &colorSpace, &channelName})
    if (t == Transfer::kDone) t = Send(fd_, s->data(), s->size(), cancel);
  ReplyHeader reply{};
  if (t == Transfer::kDone) t = Receive(fd_, &reply, sizeof reply, cancel);
  std::string message(t == Transfer::kDone ? reply.messageSize : 0, '\0');
  if (t == Transfer::kDone) t = Receive(fd_, message.data(), message.size(), cancel);
  bytes->assign(t == Transfer::kDone ? reply.fileBytes : 0, 0);
  if (t == Transfer::kDone) t = Receive(fd_, bytes->data(), bytes->size(), cancel);

  if (t == Transfer::kCancelled) {
    Stop();  // killed and reaped: it sends nothing more
    return false;
  }
  if (t == Transfer::kBroken) {
    const int status = Stop();
    throw std::runtime_error(name + ": the image writer process ended before writing it (" +
                             DescribeExit(status) + ")");
  }
  Stop();
  writerPeakKb_ = reply.peakKb;
  if (reply.status == kEncoded) return true;
  if (reply.status == kModuleMissing) throw std::runtime_error(message);
  throw std::runtime_error(name + ": " + message);
}

}  // namespace csgrt

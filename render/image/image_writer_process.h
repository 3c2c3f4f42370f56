// The render command's image encoder: a child process, forked before any thread exists, that
// loads the image module (OpenImageIO and its ~260 libraries, about 0.45 s of dynamic linking)
// while the parent reads and renders the scene, then encodes the image it is sent and sends the
// file's bytes back. The parent writes them (csg/base/output_file.h): one checked, atomic path
// for every file, whichever process encoded it.
//
// Why a process and not a thread: loading the libraries maps and relocates hundreds of files,
// and in the renderer's own address space every mmap/mprotect contends with the render threads'
// page faults (measured: classic's render phase 0.22 s alone, 0.6 s beside an in-process load,
// 0.34 s beside a load in another process).
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/image/image_module_abi.h"

namespace csgrt {

// The writer could not be given the image (the shared memory for its pixels could not be made:
// memory, or a file-size limit below the pixels' size); it is stopped, and the caller may
// encode the image itself.
class WriterUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ImageWriterProcess {
 public:
  ImageWriterProcess() = default;
  // Ends the writer: closes the channel (an idle writer exits on its own), kills a busy one, and
  // reaps it.
  ~ImageWriterProcess();
  ImageWriterProcess(const ImageWriterProcess&) = delete;
  ImageWriterProcess& operator=(const ImageWriterProcess&) = delete;

  // Forks the writer, which starts loading the image module at once. Call it while the process
  // has a single thread. False when the writer cannot be started (the caller then loads the
  // module itself).
  bool Start();
  bool Running() const { return pid_ > 0; }
  pid_t Pid() const { return pid_; }
  // True while the writer is still loading the module; waits up to waitMs for it to finish.
  // Safe to call from several threads at once (between Start and Encode).
  bool StillLoading(int waitMs) const;

  // Sends the request and its pixels (pixelBytes of them) and waits for the encoded file, which
  // it puts in *bytes. Throws std::runtime_error with the writer's message, prefixed with name
  // (the output's path), for a missing module, a failed encoding or a writer that died, and
  // WriterUnavailable when the pixels cannot be shared with it. When
  // *cancel becomes true the writer is killed and Encode returns false; true once *bytes holds
  // the file. One request per writer: it exits after answering.
  bool Encode(const CsgrtImageWriteRequest& rq, size_t pixelBytes, const std::string& name,
              const std::atomic<bool>* cancel, std::vector<unsigned char>* bytes);

  // After an Encode: how long it waited for the module to finish loading, and the writer's peak
  // resident memory (it runs beside the renderer, so the two add up).
  double SecondsWaitedForModule() const { return waited_; }
  long WriterPeakKb() const { return writerPeakKb_; }

 private:
  // Closes the channel, kills the writer if it still runs, reaps it; its wait status.
  int Stop();
  bool SharePixels(const void* pixels, size_t n);

  pid_t pid_ = -1;
  int fd_ = -1;        // our end of the socket pair
  int pixelsFd_ = -1;  // the shared memory file the pixels go through
  mutable std::atomic<bool> loaded_{false};
  double waited_ = 0;
  long writerPeakKb_ = 0;
};

}  // namespace csgrt

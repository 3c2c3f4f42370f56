// ReadImage for tests, on a thread of its own that exits before the process does: gcc 12's
// LeakSanitizer crashes at exit walking a live thread's dynamic TLS blocks of OpenImageIO's
// libraries ("Tracer caught signal 11" in the ASan lane), depending on the binary's layout.
#pragma once

#include <exception>
#include <string>
#include <thread>

#include "render/image_io.h"

namespace csgrt {

inline Image ReadImageOnAThread(const std::string& path) {
  Image img;
  std::exception_ptr error;
  std::thread([&] {
    try {
      img = ReadImage(path);
    } catch (...) {
      error = std::current_exception();
    }
  }).join();
  if (error) std::rethrow_exception(error);
  return img;
}

}  // namespace csgrt

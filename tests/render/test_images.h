// Helpers the image tests share: a fresh output folder, a test pattern, a scene rendered at its
// own size, and reading an image back.
#pragma once

#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>

#include "csg/tree.h"
#include "render/image/image_io.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace csgrt {

// An empty folder <build>/test-out/<suite>/<name> (what was there from an earlier run removed).
inline std::filesystem::path FreshTestDir(const std::string& suite, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::path(CSGRT_BINARY_DIR) / "test-out" / suite / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Every channel value a multiple of 1/255, so 8-bit formats store it exactly.
inline Image Gradient(int w, int h, int c) {
  Image img(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k)
        img.At(x, y)[k] = static_cast<float>((x + 3 * y + 7 * k) % 256) / 255;
  return img;
}

// Pseudo-random values (a fixed sequence): an image no format compresses much, so that every
// format's file is far larger than a small file-size limit or the space left on a small disk.
inline Image Noise(int w, int h, int c) {
  Image img(w, h, c);
  uint32_t x = 12345;
  for (float& v : img.pixels) {
    x = x * 1664525u + 1013904223u;
    v = static_cast<float>(x >> 8) / 16777216.0f;
  }
  return img;
}

// The scene rendered at its own size in the given view, with the other settings from s.
inline Image RenderImage(const Scene& scene, RenderMode mode, RenderSettings s = {},
                         RenderStats* stats = nullptr) {
  const CsgTree tree(*scene.root);
  s.width = scene.width;
  s.height = scene.height;
  s.mode = mode;
  return Renderer(scene, tree, s).Render(stats);
}

// ReadImage on a thread of its own that exits before the process does: gcc 12's LeakSanitizer
// crashes at exit walking a live thread's dynamic TLS blocks of OpenImageIO's libraries
// ("Tracer caught signal 11" in the ASan lane), depending on the binary's layout.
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

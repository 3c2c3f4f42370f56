// Image output through OpenImageIO, with the "nothing lost" protocol: the image is written to a
// temporary file in the output's own folder and renamed over the output only when complete, so
// a failed or interrupted render never leaves a half file or destroys an existing one.
#pragma once

#include <atomic>
#include <string>

#include "render/renderer.h"

namespace csgrt {

class ImageWriterProcess;

enum class ImageFormat { kPng, kExr, kTga, kJpeg };

// By extension, case-insensitive: .png, .exr, .tga, .jpg/.jpeg. False for anything else.
bool ImageFormatFromPath(const std::string& path, ImageFormat* f);
// EXR holds float pixels (raw distances, linear colour); the others hold 8 bits per channel.
inline bool IsFloatFormat(ImageFormat f) { return f == ImageFormat::kExr; }

// How float pixels become 8-bit values: data views (distance, normal, id) are stored as they
// are (clamped to [0, 1]); shaded colour is linear radiance, stored with the sRGB transfer curve
// as image viewers expect. Float formats always get the linear values.
enum class PixelEncoding { kLinear, kSrgb };

// Writes img to path (the format from its extension). Throws std::runtime_error on failure.
// Writes path directly: use OutputFile for the temporary-then-rename protocol.
void WriteImage(const std::string& path, const Image& img, PixelEncoding enc);
// Reads any image OpenImageIO reads, as float. Throws std::runtime_error on failure.
Image ReadImage(const std::string& path);

class OutputFile {
 public:
  // Checks, before any rendering: a known extension, an existing folder that we may write, and
  // creates the temporary file there (exclusively). Throws std::invalid_argument with a clear
  // message otherwise.
  explicit OutputFile(std::string path);
  // Removes the temporary file unless Commit() succeeded.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  ImageFormat format() const { return format_; }
  const std::string& path() const { return path_; }
  const std::string& tempPath() const { return temp_; }

  // Writes the image into the temporary file (throws on failure, the output untouched):
  // through writer when it runs (false when *cancel stopped it), else in this process.
  bool Write(const Image& img, PixelEncoding enc, ImageWriterProcess* writer = nullptr,
             const std::atomic<bool>* cancel = nullptr);
  // Renames the temporary file over the output.
  void Commit();
  // Removes the temporary file now.
  void Discard();

 private:
  std::string path_, temp_;
  ImageFormat format_;
  bool live_ = false;  // the temporary file exists and is ours
};

// The temporary file of the OutputFile alive right now, if any, for a signal handler that must
// remove it before exiting (async-signal-safe: a fixed buffer).
const char* LiveTempPath();

}  // namespace csgrt

#include "render/image/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "render/image/byte_encoding.h"
#include "render/image/image_module.h"
#include "render/image/image_writer_process.h"

namespace csgrt {

namespace fs = std::filesystem;

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

bool ImageFormatFromPath(const std::string& path, ImageFormat* f) {
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".png")
    *f = ImageFormat::kPng;
  else if (ext == ".exr")
    *f = ImageFormat::kExr;
  else if (ext == ".tga")
    *f = ImageFormat::kTga;
  else if (ext == ".jpg" || ext == ".jpeg")
    *f = ImageFormat::kJpeg;
  else
    return false;
  return true;
}

namespace {

const char* OiioFormatName(ImageFormat f) {
  switch (f) {
    case ImageFormat::kPng:
      return "png";
    case ImageFormat::kExr:
      return "openexr";
    case ImageFormat::kTga:
      return "targa";
    case ImageFormat::kJpeg:
      return "jpeg";
  }
  return "";
}

// An image as the module takes it: the request and the pixels it points to.
struct EncodedImage {
  CsgrtImageWriteRequest rq{};
  std::vector<uint8_t> bytes;  // 8-bit formats; float formats point at the image itself
  size_t pixelBytes = 0;
};

void Encode(ImageFormat format, const Image& img, PixelEncoding enc, EncodedImage* e) {
  int channels = img.channels;
  // JPEG and TGA have no one-channel float: widen grey to RGB for JPEG readers that expect it.
  const bool widen = channels == 1 && format == ImageFormat::kJpeg;
  if (widen) channels = 3;
  const bool isFloat = IsFloatFormat(format);
  CsgrtImageWriteRequest& rq = e->rq;
  rq.format = OiioFormatName(format);
  rq.width = img.width;
  rq.height = img.height;
  rq.channels = channels;
  rq.isFloat = isFloat;
  rq.colorSpace = isFloat || enc == PixelEncoding::kLinear ? "Linear" : "sRGB";
  rq.channelName = channels == 1 ? (isFloat ? "Z" : "Y") : nullptr;
  rq.jpegQuality = 95;
  // zlib's fastest level: several times faster than the default 6 on a 1920x1080 render, for
  // files a little larger (renders are mostly flat colour, which compresses well anyway).
  rq.pngCompressionLevel = 1;
  if (isFloat) {
    rq.pixels = img.pixels.data();
    e->pixelBytes = img.pixels.size() * sizeof(float);
  } else {
    const size_t n = static_cast<size_t>(img.width) * img.height;
    e->bytes.resize(n * channels);
    const ByteEncoder encoder(enc);
    encoder.Encode(img.pixels.data(), img.pixels.size(), e->bytes.data());
    if (widen)  // grey bytes at the front, spread to R = G = B from the back
      for (size_t i = n; i-- > 0;)
        e->bytes[3 * i] = e->bytes[3 * i + 1] = e->bytes[3 * i + 2] = e->bytes[i];
    rq.pixels = e->bytes.data();
    e->pixelBytes = e->bytes.size();
  }
}

// The file's bytes: encoded by writer when it runs (false when *cancel stopped it), else here.
bool EncodeWith(const std::string& name, ImageFormat format, const Image& img, PixelEncoding enc,
                ImageWriterProcess* writer, const std::atomic<bool>* cancel,
                std::vector<unsigned char>* bytes) {
  EncodedImage e;
  Encode(format, img, enc, &e);
  if (writer && writer->Running()) {
    try {
      return writer->Encode(e.rq, e.pixelBytes, name, cancel, bytes);
    } catch (const WriterUnavailable&) {
      // Only the hand-over failed: this process can still encode the image (after loading the
      // module, which the writer was loading for it).
    }
  }
  const ImageModule& m = GetImageModule();
  unsigned char* data = nullptr;
  size_t size = 0;
  char error[1024];
  if (!m.encode(&e.rq, &data, &size, error, sizeof error))
    throw std::runtime_error(name + ": " + error);
  bytes->assign(data, data + size);
  m.freeBytes(data);
  return true;
}

}  // namespace

std::vector<unsigned char> EncodeImage(ImageFormat format, const Image& img, PixelEncoding enc) {
  std::vector<unsigned char> bytes;
  EncodeWith("image", format, img, enc, nullptr, nullptr, &bytes);
  return bytes;
}

void WriteImage(const std::string& path, const Image& img, PixelEncoding enc) {
  ImageFormat f;
  if (!ImageFormatFromPath(path, &f))
    throw std::runtime_error(path + ": unknown image type (use .png, .exr, .tga, .jpg)");
  std::vector<unsigned char> bytes;
  EncodeWith(path, f, img, enc, nullptr, nullptr, &bytes);
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Image ReadImage(const std::string& path) {
  const ImageModule& m = GetImageModule();
  int w = 0, h = 0, c = 0;
  float* data = nullptr;
  char error[1024];
  if (!m.read(path.c_str(), &w, &h, &c, &data, error, sizeof error))
    throw std::runtime_error(path + ": " + error);
  Image img(w, h, c);
  std::copy(data, data + img.pixels.size(), img.pixels.begin());
  m.free(data);
  return img;
}

Rgba8Image ReadImageRgba8(const std::string& path) {
  const ImageModule& m = GetImageModule();
  Rgba8Image img;
  unsigned char* data = nullptr;
  char error[1024];
  if (!m.readRgba8(path.c_str(), &img.width, &img.height, &data, error, sizeof error))
    throw std::runtime_error(path + ": " + error);
  img.rgba.assign(data, data + static_cast<size_t>(img.width) * img.height * 4);
  m.freeBytes(data);
  return img;
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (!ImageFormatFromPath(path_, &format_))
    throw std::invalid_argument(path_ +
                                ": unknown image type (use .png, .exr, .tga, .jpg or .jpeg)");
  try {
    file_.emplace(path_);
  } catch (const OutputError& e) {
    // Before any rendering, a bad output is a bad argument like an unknown extension.
    throw std::invalid_argument(e.what());
  }
  temp_ = file_->tempPath();
}

OutputFile::~OutputFile() = default;  // the AtomicFile removes an uncommitted temporary file

bool OutputFile::Write(const Image& img, PixelEncoding enc, ImageWriterProcess* writer,
                       const std::atomic<bool>* cancel) {
  if (written_) throw std::logic_error(path_ + ": OutputFile::Write called twice");
  std::vector<unsigned char> bytes;
  try {
    if (!EncodeWith(path_, format_, img, enc, writer, cancel, &bytes)) return false;
  } catch (...) {
    file_->Discard();  // no file will come: leave nothing behind until the destructor
    throw;
  }
  file_->Write(bytes.data(), bytes.size());
  written_ = true;
  return true;
}

void OutputFile::Commit() {
  if (!written_) throw std::logic_error(path_ + ": OutputFile::Commit before Write");
  file_->Commit();
}

void OutputFile::Discard() { file_->Discard(); }

}  // namespace csgrt

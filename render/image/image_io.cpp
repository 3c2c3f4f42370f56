#include "render/image/image_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "render/image/image_module.h"
#include "render/image/image_writer_process.h"

namespace csgrt {

namespace fs = std::filesystem;

namespace {

char g_liveTemp[4096] = {0};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The inverse of the sRGB transfer curve (encode: 12.92 v below 0.0031308, else
// 1.055 v^(1/2.4) - 0.055).
double SrgbDecode(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

// Linear value -> byte. sRGB goes through the 255 linear values where the rounded byte steps
// (the inverse curve at (k + 0.5) / 255): the byte is the number of steps at or below v, the same
// bytes as rounding encode(v) * 255, without a pow per channel. A table over [0, 1) in
// kBuckets equal buckets gives the count at each bucket's start; at most a few steps lie inside
// a bucket, so a short forward scan finishes it.
class ByteEncoder {
 public:
  explicit ByteEncoder(PixelEncoding enc) : srgb_(enc == PixelEncoding::kSrgb) {
    if (!srgb_) return;
    for (int k = 0; k < 255; ++k) steps_[k] = SrgbDecode((k + 0.5) / 255);
    steps_[255] = 2;  // a sentinel above every v < 1 the scan can meet
    int k = 0;
    for (int b = 0; b < kBuckets; ++b) {
      const double start = static_cast<double>(b) / kBuckets;
      while (steps_[k] <= start) ++k;
      bucketStart_[b] = static_cast<uint8_t>(k);
    }
  }
  uint8_t operator()(double v) const {
    if (!(v > 0)) return 0;  // also NaN
    if (v >= 1) return 255;
    if (!srgb_) return static_cast<uint8_t>(std::lround(v * 255));
    int k = bucketStart_[static_cast<int>(v * kBuckets)];
    while (steps_[k] <= v) ++k;
    return static_cast<uint8_t>(k);
  }

 private:
  static constexpr int kBuckets = 4096;
  bool srgb_;
  double steps_[256] = {};
  uint8_t bucketStart_[kBuckets] = {};
};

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

void Encode(const std::string& path, ImageFormat format, const Image& img, PixelEncoding enc,
            EncodedImage* e) {
  int channels = img.channels;
  // JPEG and TGA have no one-channel float: widen grey to RGB for JPEG readers that expect it.
  const bool widen = channels == 1 && format == ImageFormat::kJpeg;
  if (widen) channels = 3;
  const bool isFloat = IsFloatFormat(format);
  CsgrtImageWriteRequest& rq = e->rq;
  rq.path = path.c_str();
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
    const ByteEncoder ToByte(enc);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < channels; ++c)
        e->bytes[i * channels + c] = ToByte(img.pixels[i * img.channels + (widen ? 0 : c)]);
    rq.pixels = e->bytes.data();
    e->pixelBytes = e->bytes.size();
  }
}

bool WriteAs(const std::string& path, ImageFormat format, const Image& img, PixelEncoding enc,
             ImageWriterProcess* writer, const std::atomic<bool>* cancel) {
  EncodedImage e;
  Encode(path, format, img, enc, &e);
  if (writer && writer->Running()) return writer->Write(e.rq, e.pixelBytes, cancel);
  char error[1024];
  if (!GetImageModule().write(&e.rq, error, sizeof error))
    throw std::runtime_error(path + ": " + error);
  return true;
}

}  // namespace

void WriteImage(const std::string& path, const Image& img, PixelEncoding enc) {
  ImageFormat f;
  if (!ImageFormatFromPath(path, &f))
    throw std::runtime_error(path + ": unknown image type (use .png, .exr, .tga, .jpg)");
  WriteAs(path, f, img, enc, nullptr, nullptr);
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

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (!ImageFormatFromPath(path_, &format_))
    throw std::invalid_argument(path_ +
                                ": unknown image type (use .png, .exr, .tga, .jpg or .jpeg)");
  const fs::path p(path_);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument(path_ + ": the output folder " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw std::invalid_argument(path_ + ": is a folder");
  if (::access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument(path_ + ": the output folder " + dir.string() + " is not writable");
  // A hidden name beside the output that keeps its extension; the pid keeps concurrent renders
  // to the same output from sharing it.
  const std::string base = ".csgrt-" + std::to_string(::getpid()) + "-" + p.filename().string();
  temp_ = (dir / base).string();
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0)
    throw std::invalid_argument(path_ + ": cannot create a file in " + dir.string() + ": " +
                                std::strerror(errno));
  ::close(fd);
  live_ = true;
  if (temp_.size() < sizeof(g_liveTemp)) std::memcpy(g_liveTemp, temp_.c_str(), temp_.size() + 1);
}

OutputFile::~OutputFile() { Discard(); }

bool OutputFile::Write(const Image& img, PixelEncoding enc, ImageWriterProcess* writer,
                       const std::atomic<bool>* cancel) {
  return WriteAs(temp_, format_, img, enc, writer, cancel);
}

void OutputFile::Commit() {
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot rename the finished image: " + ec.message());
  live_ = false;
  g_liveTemp[0] = 0;
}

void OutputFile::Discard() {
  if (!live_) return;
  g_liveTemp[0] = 0;
  ::unlink(temp_.c_str());
  live_ = false;
}

const char* LiveTempPath() { return g_liveTemp[0] ? g_liveTemp : nullptr; }

}  // namespace csgrt

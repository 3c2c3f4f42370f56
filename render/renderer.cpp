#include "render/renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <new>
#include <stdexcept>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "render/shading.h"
#include "render/tile_scheduler.h"

namespace csgrt {

const char* ToString(RenderMode m) {
  switch (m) {
    case RenderMode::kColor:
      return "color";
    case RenderMode::kDistance:
      return "distance";
    case RenderMode::kNormal:
      return "normal";
    case RenderMode::kId:
      return "id";
  }
  return "?";
}

bool ParseRenderMode(const std::string& s, RenderMode* m) {
  for (RenderMode k :
       {RenderMode::kColor, RenderMode::kDistance, RenderMode::kNormal, RenderMode::kId})
    if (s == ToString(k)) {
      *m = k;
      return true;
    }
  return false;
}

namespace {

// Transparent huge pages are 2 MB on x86-64 and arm64 (4 kB base pages); smaller buffers take
// ordinary pages.
constexpr size_t kHugePage = size_t{2} << 20;

}  // namespace

void* AllocatePixelBuffer(size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
  const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = ::operator new (rounded, std::align_val_t{kHugePage});
#if defined(MADV_HUGEPAGE)
  // Advice only: where the kernel has no huge pages to give, the buffer takes small ones.
  ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
  return p;
}

void FreePixelBuffer(void* p, size_t bytes) {
  if (bytes < kHugePage)
    ::operator delete(p);
  else
    ::operator delete (p, std::align_val_t{kHugePage});
}

namespace {

// The depth ramp from the finite part of the scene: the union of the finite leaf bounds (an
// unbounded half-space would make the whole box infinite).
Bounds3 FiniteBounds(const CsgTree& tree) {
  if (tree.Bounds().IsFinite()) return tree.Bounds();
  Bounds3 b;
  for (const CompiledLeaf& l : tree.Leaves())
    if (l.worldBounds.IsFinite()) b.Extend(l.worldBounds);
  return b;
}

// A flat, well-spread colour per (leaf, face) for the id view.
Vec3 IdColor(const Boundary& b) {
  // SplitMix64's finalizer: every bit of (leaf, face) moves every channel.
  uint64_t h = (static_cast<uint64_t>(b.leaf) << 32 | b.face) + 0x9E3779B97F4A7C15ull;
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
  h ^= h >> 31;
  auto channel = [&](int shift) { return 0.25 + 0.75 * ((h >> shift) & 0xff) / 255.0; };
  return Vec3(channel(0), channel(8), channel(16));
}

// One sample's value in a view: colour, normal or id as RGB, the distance ramp in x. Raw
// distances are not traced here (they are point samples of t, not a value to filter).
class SampleTracer {
 public:
  SampleTracer(const Scene& scene, const CsgTree& tree, RenderMode mode,
               const ShadeOptions& shading, double tmin, double near, double far)
      : scene_(scene),
        tree_(tree),
        shader_(scene, tree, shading),
        mode_(mode),
        tmin_(tmin),
        near_(near),
        far_(far) {}

  Vec3 operator()(const Ray& r, TraceScratch& s) const {
    Boundary hit;
    if (!FindVisibleHit(tree_, r, tmin_, s, &hit)) return Miss();
    return AtHit(r, hit, s);
  }

  // The same for count rays: out[i] = (*this)(rays[i], s). The visible hits are found a packet
  // at a time.
  void operator()(const Ray* rays, size_t count, Vec3* out, TraceScratch& s) const {
    for (size_t first = 0; first < count; first += kPacketLanes) {
      const size_t n = std::min(kPacketLanes, count - first);
      Boundary hits[kPacketLanes];
      const uint32_t found = VisibleHits(rays + first, n, hits, s);
      if (mode_ == RenderMode::kColor) {
        for (size_t i = 0; i < n; ++i)
          if (!(found >> i & 1)) out[first + i] = Miss();
        shader_.ShadePacket(packets_, rays + first, hits, found, n, out + first, s);
        continue;
      }
      for (size_t i = 0; i < n; ++i)
        out[first + i] = found >> i & 1 ? AtHit(rays[first + i], hits[i], s) : Miss();
    }
  }

  // The visible hit's t of each ray (+inf for a miss): raw distances.
  void Distances(const Ray* rays, size_t count, double* out, TraceScratch& s) const {
    for (size_t first = 0; first < count; first += kPacketLanes) {
      const size_t n = std::min(kPacketLanes, count - first);
      Boundary hits[kPacketLanes];
      const uint32_t found = VisibleHits(rays + first, n, hits, s);
      for (size_t i = 0; i < n; ++i) out[first + i] = found >> i & 1 ? hits[i].t : kInf;
    }
  }

 private:
  // FindVisibleHit for n <= kPacketLanes rays as one packet.
  uint32_t VisibleHits(const Ray* rays, size_t n, Boundary* hits, TraceScratch& s) const {
    simd::RayPacket packet;
    for (size_t i = 0; i < n; ++i) packet.Add(rays[i], TRange{tmin_, kInf});
    return FindVisibleHits(tree_, packets_, packet, (1u << n) - 1, s, hits);
  }

  Vec3 Miss() const { return mode_ == RenderMode::kColor ? scene_.background : Vec3::Zero(); }

  Vec3 AtHit(const Ray& r, const Boundary& hit, TraceScratch& s) const {
    switch (mode_) {
      case RenderMode::kColor:
        return shader_.Shade(r, hit, s);
      case RenderMode::kNormal:
        return scene_.absNormals ? tree_.WorldNormal(r, hit).cwiseAbs().eval()
                                 : (0.5 * (tree_.WorldNormal(r, hit) + Vec3::Ones())).eval();
      case RenderMode::kId:
        return IdColor(hit);
      case RenderMode::kDistance:
        return Vec3(std::clamp((far_ - hit.t) / (far_ - near_), 0.0, 1.0), 0, 0);
    }
    return Vec3::Zero();
  }

  const Scene& scene_;
  const CsgTree& tree_;
  const Shader shader_;
  const PacketTracer packets_{tree_};
  RenderMode mode_;
  double tmin_, near_, far_;
};

}  // namespace

Renderer::Renderer(const Scene& scene, const CsgTree& tree, const RenderSettings& settings)
    : scene_(scene),
      tree_(tree),
      settings_(settings),
      camera_(scene.camera, settings.width, settings.height) {
  if (settings_.samples < 1) throw std::invalid_argument("samples must be at least 1");
  if (std::string why = CheckSampleCount(settings_.sampler, settings_.samples); !why.empty())
    throw std::invalid_argument(why);
  if (std::string why = CheckFilterSpec(settings_.filter); !why.empty())
    throw std::invalid_argument(why);
  if (settings_.tileSize < 1) throw std::invalid_argument("tile size must be at least 1");
  if (settings_.threads < 0) throw std::invalid_argument("threads must not be negative");
  if (settings_.depthRangeGiven) {
    near_ = settings_.depthNear;
    far_ = settings_.depthFar;
    if (!std::isfinite(near_) || !std::isfinite(far_) || !(far_ > near_))
      throw std::invalid_argument("depth range: need finite NEAR < FAR");
  } else if (!camera_.DepthRange(FiniteBounds(tree_), &near_, &far_)) {
    near_ = 0;  // nothing finite to frame: any ramp
    far_ = 1;
  }
}

uint64_t Renderer::TileCount() const {
  const uint64_t ts = settings_.tileSize;
  return ((settings_.width + ts - 1) / ts) * ((settings_.height + ts - 1) / ts);
}

bool Renderer::PointSampled() const {
  return settings_.mode == RenderMode::kId ||
         (settings_.mode == RenderMode::kDistance && settings_.rawDistance);
}

PixelSampler Renderer::Sampler() const {
  return PointSampled() ? PixelSampler::Centre()
                        : PixelSampler(settings_.sampler, settings_.samples);
}

int Renderer::Threads() const {
  return settings_.threads > 0 ? settings_.threads : DefaultThreadCount();
}

int Renderer::Channels() const { return settings_.mode == RenderMode::kDistance ? 1 : 3; }

std::vector<TileRect> Renderer::Tiles() const {
  const int ts = settings_.tileSize, width = settings_.width, height = settings_.height;
  std::vector<TileRect> tiles;
  for (int y = 0; y < height; y += ts)
    for (int x = 0; x < width; x += ts)
      tiles.push_back({x, y, std::min(x + ts, width), std::min(y + ts, height)});
  return tiles;
}

Image Renderer::Render(RenderStats* stats) const {
  // The tiles cover the image and write every pixel, so it is not zeroed first.
  Image img = Image::Uninitialized(settings_.width, settings_.height, Channels());
  // One tile list, scheduled dynamically; each pixel depends only on its own coordinates, so
  // the image is the same for any thread count and schedule.
  const std::vector<TileRect> tiles = Tiles();
  std::vector<unsigned char> started(tiles.size(), 0);  // each written by its worker alone
  std::atomic<size_t> next{0};
  const int channels = img.channels;
  if (stats) *stats = RenderStats{};
  auto copyRows = [&](const TileRect& t, const float* pixels) {
    const size_t row = static_cast<size_t>(t.Width()) * channels;
    for (int y = t.y0; y < t.y1; ++y) std::copy_n(pixels + (y - t.y0) * row, row, img.At(t.x0, y));
  };
  RenderTiles(
      [&](TileRect* t) {
        const size_t i = next.fetch_add(1, std::memory_order_relaxed);
        if (i >= tiles.size()) return false;
        started[i] = 1;
        *t = tiles[i];
        return true;
      },
      copyRows, stats);
  // A cancelled render leaves tiles that were never handed out (one handed out is rendered and
  // copied before its worker stops): those are black, as when the image was zeroed.
  if (next.load() < tiles.size()) {
    const std::vector<float> black(static_cast<size_t>(settings_.tileSize) * channels, 0.0f);
    for (size_t i = 0; i < tiles.size(); ++i)
      if (!started[i])
        for (int y = tiles[i].y0; y < tiles[i].y1; ++y)
          std::copy_n(black.data(), static_cast<size_t>(tiles[i].Width()) * channels,
                      img.At(tiles[i].x0, y));
  }
  return img;
}

void Renderer::RenderTiles(const TileSource& nextTile, const TileSink& finished,
                           RenderStats* stats) const {
  const RenderMode mode = settings_.mode;
  const bool raw = mode == RenderMode::kDistance && settings_.rawDistance;
  const PixelSampler sampler = Sampler();
  const int n = sampler.count();
  const bool filtered = !PointSampled() && settings_.filter.kind != FilterKind::kNone;
  const ReconstructionFilter filter(settings_.filter);
  const int margin = filtered ? filter.SupportRadius() : 0;
  const int channels = Channels();
  const int width = settings_.width, height = settings_.height;
  const double tmin = camera_.TMin();
  const SampleTracer trace(scene_, tree_, mode,
                           ShadeOptions{settings_.shadows, settings_.bounces, settings_.weight},
                           tmin, near_, far_);
  const int ts = settings_.tileSize;

  const int threads = Threads();
  // One scratch per worker, each on its own cache lines (the ray counters change per ray), with
  // its buffers sized once here: nothing is allocated per tile or pixel.
  struct FilmSample {
    float x, y;  // offset in the pixel
    float v[3];
  };
  struct alignas(64) WorkerScratch {
    TraceScratch s;
    std::vector<double> offsets;   // one pixel's sample offsets
    std::vector<FilmSample> film;  // a tile's samples with its margin (filtered only)
    std::vector<float> pixels;     // the tile being rendered, row by row
    // One row's samples (with the filter's margin): traced together, a packet at a time.
    std::vector<Ray> rays;
    std::vector<Vec3> values;
    std::vector<double> distances;
    uint64_t marginSamples = 0, unweightedPixels = 0, tiles = 0;
  };
  const size_t filmPixels = filtered ? static_cast<size_t>(std::min(ts, width) + 2 * margin) *
                                           static_cast<size_t>(std::min(ts, height) + 2 * margin)
                                     : 0;
  std::vector<WorkerScratch> scratch(static_cast<size_t>(threads));
  for (WorkerScratch& w : scratch) {
    w.offsets.resize(2 * static_cast<size_t>(n));
    w.film.resize(filmPixels * n);
    w.pixels.resize(static_cast<size_t>(std::min(ts, width)) * std::min(ts, height) * channels);
    const size_t rowSamples = static_cast<size_t>(std::min(ts, width) + 2 * margin) * n;
    w.rays.resize(rowSamples);
    w.values.resize(rowSamples);
    w.distances.resize(rowSamples);
  }
  std::atomic<bool> cancelled{false}, exhausted{false};
  const double invCount = 1.0 / n;
  auto pixelIndex = [&](int x, int y) { return static_cast<uint64_t>(y) * width + x; };

  // Offsets the same in every pixel (one centred sample, the uniform grid): drawn once, and the
  // view-plane coordinate of each column's and each row's samples computed once per render,
  // which takes the camera's divisions out of the pixel loop (the rays are the same bits).
  const bool sameOffsets = sampler.SameForEveryPixel();
  std::vector<double> fixedOffsets, screenX, screenY;
  if (sameOffsets) {
    fixedOffsets.resize(2 * static_cast<size_t>(n));
    sampler.Offsets(0, fixedOffsets.data());
    screenX.resize(static_cast<size_t>(width) * n);
    screenY.resize(static_cast<size_t>(height) * n);
    for (int x = 0; x < width; ++x)
      for (int k = 0; k < n; ++k)
        screenX[static_cast<size_t>(x) * n + k] = camera_.ScreenX(x + fixedOffsets[2 * k]);
    for (int y = 0; y < height; ++y)
      for (int k = 0; k < n; ++k)
        screenY[static_cast<size_t>(y) * n + k] = camera_.ScreenY(y + fixedOffsets[2 * k + 1]);
  }
  // Pixel (x, y)'s sample offsets, x then y per sample: the fixed ones, or drawn into w's.
  auto offsetsOf = [&](int x, int y, double* drawn) -> const double* {
    if (sameOffsets) return fixedOffsets.data();
    sampler.Offsets(pixelIndex(x, y), drawn);
    return drawn;
  };
  // The camera ray of pixel (x, y)'s sample k; off is what offsetsOf gave for the pixel.
  auto cameraRay = [&](int x, int y, int k, const double* off) {
    if (sameOffsets)
      return camera_.Through(screenX[static_cast<size_t>(x) * n + k],
                             screenY[static_cast<size_t>(y) * n + k]);
    return camera_.Generate(x + off[2 * k], y + off[2 * k + 1]);
  };

  // Raw distances: t of the visible hit through the pixel's centre (+inf for a miss).
  auto rawTile = [&](const TileRect& tr, WorkerScratch& w) {
    const size_t tw = static_cast<size_t>(tr.Width());
    for (int y = tr.y0; y < tr.y1; ++y) {
      for (int x = tr.x0; x < tr.x1; ++x)
        w.rays[x - tr.x0] = cameraRay(x, y, 0, offsetsOf(x, y, w.offsets.data()));
      trace.Distances(w.rays.data(), tw, w.distances.data(), w.s);
      for (size_t i = 0; i < tw; ++i)
        w.pixels[static_cast<size_t>(y - tr.y0) * tw + i] = static_cast<float>(w.distances[i]);
    }
  };

  // No filter: each pixel the average of its own samples.
  auto plainTile = [&](const TileRect& tr, WorkerScratch& w) {
    const size_t tw = static_cast<size_t>(tr.Width());
    for (int y = tr.y0; y < tr.y1; ++y) {
      for (int x = tr.x0; x < tr.x1; ++x) {
        const double* off = offsetsOf(x, y, w.offsets.data());
        for (int k = 0; k < n; ++k) w.rays[(x - tr.x0) * n + k] = cameraRay(x, y, k, off);
      }
      trace(w.rays.data(), tw * n, w.values.data(), w.s);
      for (size_t i = 0; i < tw; ++i) {
        Vec3 sum = Vec3::Zero();
        for (int k = 0; k < n; ++k) sum += w.values[i * n + k];
        float* px = &w.pixels[(static_cast<size_t>(y - tr.y0) * tw + i) * channels];
        for (int c = 0; c < channels; ++c) px[c] = static_cast<float>(sum[c] * invCount);
      }
    }
  };

  // A filter: the tile's samples and those of a margin of neighbours, regenerated (they are
  // functions of their pixels), then each pixel the filter-weighted mean of the samples in its
  // support, in a fixed order, so tiles need nothing from each other.
  auto filteredTile = [&](const TileRect& tr, WorkerScratch& w) {
    const int ex0 = std::max(0, tr.x0 - margin), ex1 = std::min(width, tr.x1 + margin);
    const int ey0 = std::max(0, tr.y0 - margin), ey1 = std::min(height, tr.y1 + margin);
    const int ew = ex1 - ex0;
    FilmSample* film = w.film.data();
    for (int y = ey0; y < ey1; ++y) {
      for (int x = ex0; x < ex1; ++x) {
        const double* off = offsetsOf(x, y, w.offsets.data());
        FilmSample* f = film + (static_cast<size_t>(y - ey0) * ew + (x - ex0)) * n;
        for (int k = 0; k < n; ++k) {
          w.rays[(x - ex0) * n + k] = cameraRay(x, y, k, off);
          f[k].x = static_cast<float>(off[2 * k]);
          f[k].y = static_cast<float>(off[2 * k + 1]);
        }
        if (x < tr.x0 || x >= tr.x1 || y < tr.y0 || y >= tr.y1) w.marginSamples += n;
      }
      trace(w.rays.data(), static_cast<size_t>(ew) * n, w.values.data(), w.s);
      FilmSample* row = film + static_cast<size_t>(y - ey0) * ew * n;
      for (size_t i = 0; i < static_cast<size_t>(ew) * n; ++i)
        for (int c = 0; c < 3; ++c) row[i].v[c] = static_cast<float>(w.values[i][c]);
    }
    for (int y = tr.y0; y < tr.y1; ++y)
      for (int x = tr.x0; x < tr.x1; ++x) {
        double sum[3] = {0, 0, 0}, wsum = 0;
        for (int qy = std::max(ey0, y - margin); qy <= std::min(ey1 - 1, y + margin); ++qy)
          for (int qx = std::max(ex0, x - margin); qx <= std::min(ex1 - 1, x + margin); ++qx) {
            const FilmSample* f = film + (static_cast<size_t>(qy - ey0) * ew + (qx - ex0)) * n;
            const double dx = qx - x - 0.5, dy = qy - y - 0.5;
            for (int k = 0; k < n; ++k) {
              const double wt = filter.Weight(dx + f[k].x, dy + f[k].y);
              if (wt == 0) continue;
              for (int c = 0; c < channels; ++c) sum[c] += wt * f[k].v[c];
              wsum += wt;
            }
          }
        float* px =
            &w.pixels[(static_cast<size_t>(y - tr.y0) * tr.Width() + (x - tr.x0)) * channels];
        if (wsum > 0) {
          for (int c = 0; c < channels; ++c) px[c] = static_cast<float>(sum[c] / wsum);
          continue;
        }
        // No sample of this pixel's support has weight (a filter narrower than the samples'
        // spacing): its own samples' average rather than 0/0.
        ++w.unweightedPixels;
        const FilmSample* f = film + (static_cast<size_t>(y - ey0) * ew + (x - ex0)) * n;
        for (int c = 0; c < channels; ++c) {
          double s = 0;
          for (int k = 0; k < n; ++k) s += f[k].v[c];
          px[c] = static_cast<float>(s * invCount);
        }
      }
  };

  // Each worker takes tiles until none is left (or the render is cancelled); only one worker
  // renders while holdExtraThreads says so and tiles may still come.
  auto work = [&](size_t, int worker) {
    WorkerScratch& w = scratch[worker];
    if (worker > 0 && settings_.holdExtraThreads)
      while (!exhausted.load(std::memory_order_relaxed) && settings_.holdExtraThreads(2)) {
      }
    TileRect t;
    for (;;) {
      if (settings_.cancel && settings_.cancel->load(std::memory_order_relaxed)) {
        cancelled.store(true, std::memory_order_relaxed);
        return;
      }
      if (!nextTile(&t)) {
        exhausted.store(true, std::memory_order_relaxed);
        return;
      }
      if (raw)
        rawTile(t, w);
      else if (filtered)
        filteredTile(t, w);
      else
        plainTile(t, w);
      finished(t, w.pixels.data());
      ++w.tiles;
      if (settings_.tilesDone) settings_.tilesDone->fetch_add(1, std::memory_order_relaxed);
    }
  };
  ForEachTile(static_cast<size_t>(threads), threads, work);

  if (stats) {
    for (const WorkerScratch& w : scratch) {
      const TraceScratch& s = w.s;
      stats->primaryRays += s.primaryRays;
      stats->shadowRays += s.shadowRays;
      stats->secondaryRays += s.secondaryRays;
      stats->eval.Add(s.eval.counters);
      stats->marginSamples += w.marginSamples;
      stats->unweightedPixels += w.unweightedPixels;
      stats->tiles += w.tiles;
    }
    stats->samplesPerPixel = n;
    stats->threads = threads;
    stats->depthNear = near_;
    stats->depthFar = far_;
    stats->cancelled = stats->cancelled || cancelled.load() ||
                       (settings_.cancel && settings_.cancel->load(std::memory_order_relaxed));
  }
}

Image Renderer::RenderSamples(int zoom) const {
  if (zoom < 1) throw std::invalid_argument("the samples image's zoom must be at least 1");
  const int width = settings_.width, height = settings_.height;
  const PixelSampler sampler = Sampler();
  const int n = sampler.count();
  const SampleTracer trace(scene_, tree_, settings_.mode,
                           ShadeOptions{settings_.shadows, settings_.bounces, settings_.weight},
                           camera_.TMin(), near_, far_);
  const int zw = width * zoom, zh = height * zoom;
  Image img(zw, zh, 3);
  TraceScratch s;
  std::vector<double> off(2 * static_cast<size_t>(n));
  // Drawn in the course's frame (pixel rows counted from the bottom, y up) and flipped, so each
  // sample lands on the zoomed pixel the course's drawing gives it.
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px) {
      const int j = height - 1 - py;  // the course's row
      const float grey = (px + j) % 2 == 0 ? 0.2f : 0.0f;
      for (int zy = py * zoom; zy < (py + 1) * zoom; ++zy)
        for (int zx = px * zoom; zx < (px + 1) * zoom; ++zx) {
          float* p = img.At(zx, zy);
          p[0] = p[1] = p[2] = grey;
        }
      sampler.Offsets(static_cast<uint64_t>(py) * width + px, off.data());
      for (int k = 0; k < n; ++k) {
        const double sx = off[2 * k], sy = off[2 * k + 1];
        Vec3 v = trace(camera_.Generate(px + sx, py + sy), s);
        if (settings_.mode == RenderMode::kDistance) v = Vec3::Constant(v[0]);
        const int x = std::min(static_cast<int>(std::floor((px + sx) * zoom)), zw - 1);
        const int yUp = std::min(static_cast<int>(std::floor((j + (1 - sy)) * zoom)), zh - 1);
        float* p = img.At(x, zh - 1 - yUp);
        for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(v[c]);
      }
    }
  return img;
}

Image Renderer::RenderFilter(int zoom) const {
  if (zoom < 1) throw std::invalid_argument("the filter image's zoom must be at least 1");
  const int width = settings_.width, height = settings_.height;
  const ReconstructionFilter filter(settings_.filter);
  const int r = filter.SupportRadius();
  const int zw = width * zoom + 1, zh = height * zoom + 1;
  Image img(zw, zh, 3);
  // In the course's frame (rows from the bottom), flipped when stored.
  auto set = [&](int x, int yUp, float r0, float g, float b) {
    float* p = img.At(x, zh - 1 - yUp);
    p[0] = r0;
    p[1] = g;
    p[2] = b;
  };
  for (int y = 0; y < zh; ++y)
    for (int x = 0; x < zw; ++x) set(x, y, 0, 0, 0.5f);
  const int ci = width / 2, cj = height / 2;
  for (int i = ci - r; i <= ci + r; ++i)
    for (int j = cj - r; j <= cj + r; ++j) {
      if (i < 0 || i >= width || j < 0 || j >= height) continue;
      for (int i2 = 0; i2 < zoom; ++i2)
        for (int j2 = 0; j2 < zoom; ++j2) {
          const double x = i + static_cast<double>(i2) / zoom - (ci + 0.5);
          const double y = j + static_cast<double>(j2) / zoom - (cj + 0.5);
          const float wt = static_cast<float>(filter.Weight(x, y));
          set(i * zoom + i2, j * zoom + j2, wt, wt, wt);
        }
    }
  for (int y = 0; y < zh; ++y)
    for (int x = 0; x < zw; ++x)
      if (x % zoom == 0 || y % zoom == 0) set(x, y, 0, 0, 1);
  return img;
}

}  // namespace csgrt

#include "render/distributed/distributed_render.h"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace csgrt {

namespace {

enum Tag : int {
  kTagRequest = 1,  // rank -> 0: int32, how many tiles it wants
  kTagTiles = 2,    // 0 -> rank: int32 tile indices; none: no more
  kTagPixels = 3,   // rank -> 0: int32 count, count tile indices, then their pixels in order
  kTagStats = 4,    // rank -> 0: its counters (the last message of a render)
  kTagFrame = 5,    // rank -> 0: int32 frame, int32 width, height, channels, then the pixels
};

// Polling interval of the thread that talks MPI while the render threads work: short beside a
// tile (milliseconds), long enough to leave the core to them.
void Nap() {
  const timespec ts{0, 200 * 1000};
  ::nanosleep(&ts, nullptr);
}

// The counters a rank sends rank 0 at the end of a render.
struct WireStats {
  uint64_t primaryRays, shadowRays, secondaryRays;
  EvalCounters eval;
  uint64_t marginSamples, unweightedPixels, tiles;
  int32_t threads, cancelled;
};

WireStats ToWire(const RenderStats& s) {
  return {s.primaryRays, s.shadowRays,    s.secondaryRays,
          s.eval,        s.marginSamples, s.unweightedPixels,
          s.tiles,       s.threads,       s.cancelled ? 1 : 0};
}

void AddWire(const WireStats& w, RenderStats* s) {
  s->primaryRays += w.primaryRays;
  s->shadowRays += w.shadowRays;
  s->secondaryRays += w.secondaryRays;
  s->eval.Add(w.eval);
  s->marginSamples += w.marginSamples;
  s->unweightedPixels += w.unweightedPixels;
  s->tiles += w.tiles;
  s->threads += w.threads;
  s->cancelled = s->cancelled || w.cancelled;
}

size_t TileFloats(const TileRect& t, int channels) {
  return static_cast<size_t>(t.Width()) * t.Height() * channels;
}

// The tiles a rank's threads render next, filled by the thread that talks MPI.
struct LocalQueue {
  std::mutex m;
  std::condition_variable ready;
  std::deque<int> tiles;
  bool noMore = false;

  // For the render threads: the next tile, waiting for one; false when no more will come.
  bool Take(int* tile) {
    std::unique_lock<std::mutex> lock(m);
    ready.wait(lock, [&] { return !tiles.empty() || noMore; });
    if (tiles.empty()) return false;
    *tile = tiles.front();
    tiles.pop_front();
    return true;
  }
  void Finish() {
    {
      std::lock_guard<std::mutex> lock(m);
      noMore = true;
    }
    ready.notify_all();
  }
};

// A tile's place in Renderer::Tiles() (row by row, tileSize apart).
int32_t TileIndex(const TileRect& t, int tileSize, int columns) {
  return (t.y0 / tileSize) * columns + t.x0 / tileSize;
}

Image RenderAsRoot(const Renderer& renderer, const MpiSession& mpi, RenderStats* stats) {
  const std::vector<TileRect> tiles = renderer.Tiles();
  const int channels = renderer.Channels();
  // Not zeroed first: the loop below ends when every tile is in (the tiles cover the image) or
  // the render was cancelled, which *stats reports and after which nothing writes the image.
  Image img = Image::Uninitialized(renderer.settings().width, renderer.settings().height, channels);

  LocalQueue local;  // rank 0's own threads take from the shared queue below, through this
  std::deque<int> queue;
  for (int i = 0; i < static_cast<int>(tiles.size()); ++i) queue.push_back(i);
  std::vector<int> owner(tiles.size(), -1);  // the rank a tile was handed to, until it returns
  std::atomic<size_t> localDone{0};
  size_t remoteDone = 0;

  auto copyIn = [&](const TileRect& t, const float* px) {
    const size_t row = static_cast<size_t>(t.Width()) * channels;
    for (int y = t.y0; y < t.y1; ++y) std::memcpy(img.At(t.x0, y), px + (y - t.y0) * row, row * 4);
  };

  // Rank 0's threads take tiles from the same queue as the other ranks.
  RenderStats own;
  std::atomic<bool> ownFinished{false};
  std::thread renderThread([&] {
    renderer.RenderTiles(
        [&](TileRect* t) {
          std::unique_lock<std::mutex> lock(local.m);
          local.ready.wait(lock, [&] { return !queue.empty() || local.noMore; });
          if (queue.empty()) return false;
          *t = tiles[static_cast<size_t>(queue.front())];
          queue.pop_front();
          return true;
        },
        [&](const TileRect& t, const float* px) {
          copyIn(t, px);
          localDone.fetch_add(1);
        },
        &own);
    ownFinished.store(true);
  });

  const int workers = mpi.Size() - 1;
  int statsReceived = 0;
  bool cancelled = false;
  RenderStats remote;
  remote.threads = 0;
  std::vector<int> indices;
  std::vector<float> pixels;
  const std::atomic<bool>* cancel = renderer.settings().cancel;
  for (;;) {
    const bool imageDone = localDone.load() + remoteDone == tiles.size();
    if (cancel && cancel->load()) cancelled = true;
    if (!cancelled && (ownFinished.load() && !imageDone)) {
      // Rank 0's threads stopped before the image was done: it was cancelled.
      cancelled = true;
    }
    if (imageDone || cancelled) local.Finish();
    if (statsReceived == workers && (imageDone || cancelled)) break;
    MpiMessage msg;
    if (!mpi.Probe(-1, -1, &msg)) {
      Nap();
      continue;
    }
    if (msg.tag == kTagRequest) {
      int32_t want = 0;
      mpi.Recv(&want, sizeof want, msg.source, kTagRequest);
      indices.clear();
      {
        std::lock_guard<std::mutex> lock(local.m);
        while (!cancelled && !queue.empty() && static_cast<int>(indices.size()) < want) {
          indices.push_back(queue.front());
          owner[static_cast<size_t>(queue.front())] = msg.source;
          queue.pop_front();
        }
      }
      mpi.Send(indices.data(), indices.size() * sizeof(int32_t), msg.source, kTagTiles);
    } else if (msg.tag == kTagPixels) {
      std::vector<char> buf(msg.bytes);
      mpi.Recv(buf.data(), buf.size(), msg.source, kTagPixels);
      int32_t count = 0;
      std::memcpy(&count, buf.data(), sizeof count);
      const char* p = buf.data() + sizeof count + sizeof(int32_t) * static_cast<size_t>(count);
      for (int k = 0; k < count; ++k) {
        int32_t i = 0;
        std::memcpy(&i, buf.data() + sizeof count + sizeof(int32_t) * k, sizeof i);
        const TileRect& t = tiles.at(static_cast<size_t>(i));
        const size_t n = TileFloats(t, channels);
        pixels.resize(n);
        std::memcpy(pixels.data(), p, n * sizeof(float));
        p += n * sizeof(float);
        copyIn(t, pixels.data());
        owner[static_cast<size_t>(i)] = -1;
        ++remoteDone;
        if (std::atomic<uint64_t>* done = renderer.settings().tilesDone) done->fetch_add(1);
      }
    } else if (msg.tag == kTagStats) {
      WireStats w{};
      mpi.Recv(&w, sizeof w, msg.source, kTagStats);
      AddWire(w, &remote);
      ++statsReceived;
      // Tiles handed to a rank that stopped without sending them (it was interrupted) go back
      // to the queue, for whoever is still rendering.
      std::lock_guard<std::mutex> lock(local.m);
      for (size_t i = 0; i < owner.size(); ++i)
        if (owner[i] == msg.source) {
          owner[i] = -1;
          queue.push_front(static_cast<int>(i));
        }
      local.ready.notify_all();
    } else {
      throw std::runtime_error("MPI: unexpected message (tag " + std::to_string(msg.tag) +
                               ") from rank " + std::to_string(msg.source));
    }
  }
  renderThread.join();
  if (stats) {
    *stats = own;
    AddWire(ToWire(remote), stats);
    stats->ranks = mpi.Size();
    stats->cancelled = stats->cancelled || cancelled || remote.cancelled;
  }
  return img;
}

Image RenderAsWorker(const Renderer& renderer, const MpiSession& mpi, RenderStats* stats) {
  const std::vector<TileRect> tiles = renderer.Tiles();
  const int channels = renderer.Channels();
  const int tileSize = renderer.settings().tileSize;
  const int columns = (renderer.settings().width + tileSize - 1) / tileSize;
  const int threads = renderer.Threads();
  LocalQueue local;
  struct Done {
    int32_t index;
    std::vector<float> pixels;
  };
  std::mutex outMutex;
  std::vector<Done> outbox;
  RenderStats own;
  std::atomic<bool> renderFinished{false};
  std::thread renderThread([&] {
    renderer.RenderTiles(
        [&](TileRect* t) {
          int i = 0;
          if (!local.Take(&i)) return false;
          *t = tiles[static_cast<size_t>(i)];
          return true;
        },
        [&](const TileRect& t, const float* px) {
          Done d{TileIndex(t, tileSize, columns),
                 std::vector<float>(px, px + TileFloats(t, channels))};
          std::lock_guard<std::mutex> lock(outMutex);
          outbox.push_back(std::move(d));
        },
        &own);
    renderFinished.store(true);
  });

  bool asked = false, noMore = false;
  std::vector<Done> sending;
  std::vector<char> buf;
  const std::atomic<bool>* cancel = renderer.settings().cancel;
  for (;;) {
    // Interrupted: the threads stop taking tiles, also those waiting for one.
    if (cancel && cancel->load()) local.Finish();
    const bool finished = renderFinished.load();
    {
      std::lock_guard<std::mutex> lock(outMutex);
      sending.swap(outbox);
    }
    if (!sending.empty()) {
      buf.clear();
      const int32_t count = static_cast<int32_t>(sending.size());
      auto put = [&](const void* p, size_t n) {
        buf.insert(buf.end(), static_cast<const char*>(p), static_cast<const char*>(p) + n);
      };
      put(&count, sizeof count);
      for (const Done& d : sending) put(&d.index, sizeof d.index);
      for (const Done& d : sending) put(d.pixels.data(), d.pixels.size() * sizeof(float));
      mpi.Send(buf.data(), buf.size(), 0, kTagPixels);
      sending.clear();
    }
    if (finished) break;  // every tile it was given is sent (or it was interrupted)
    size_t queued;
    {
      std::lock_guard<std::mutex> lock(local.m);
      queued = local.tiles.size();
    }
    // Ask again while the threads still have a tile each, so they never wait for the network.
    if (!asked && !noMore && queued < static_cast<size_t>(threads)) {
      const int32_t want = 2 * threads - static_cast<int32_t>(queued);
      mpi.Send(&want, sizeof want, 0, kTagRequest);
      asked = true;
    }
    MpiMessage msg;
    if (asked && mpi.Probe(0, kTagTiles, &msg)) {
      std::vector<int32_t> given(msg.bytes / sizeof(int32_t));
      mpi.Recv(given.data(), msg.bytes, 0, kTagTiles);
      asked = false;
      if (given.empty()) {
        noMore = true;
        local.Finish();
      } else {
        {
          std::lock_guard<std::mutex> lock(local.m);
          local.tiles.insert(local.tiles.end(), given.begin(), given.end());
        }
        local.ready.notify_all();
      }
      continue;
    }
    Nap();
  }
  renderThread.join();
  // A request still unanswered (the render was interrupted): take the answer, so no message is
  // left in flight; the tiles it names go back to rank 0's queue with this rank's stats.
  if (asked) {
    MpiMessage msg;
    while (!mpi.Probe(0, kTagTiles, &msg)) Nap();
    std::vector<int32_t> given(msg.bytes / sizeof(int32_t));
    mpi.Recv(given.data(), msg.bytes, 0, kTagTiles);
  }
  const WireStats w = ToWire(own);
  mpi.Send(&w, sizeof w, 0, kTagStats);
  if (stats) *stats = own;
  return Image();
}

}  // namespace

Image RenderAcrossRanks(const Renderer& renderer, const MpiSession& mpi, RenderStats* stats) {
  return mpi.IsRoot() ? RenderAsRoot(renderer, mpi, stats) : RenderAsWorker(renderer, mpi, stats);
}

void SendImage(const MpiSession& mpi, int frame, const Image& img) {
  std::vector<char> buf(4 * sizeof(int32_t) + img.pixels.size() * sizeof(float));
  const int32_t head[4] = {frame, img.width, img.height, img.channels};
  std::memcpy(buf.data(), head, sizeof head);
  std::memcpy(buf.data() + sizeof head, img.pixels.data(), img.pixels.size() * sizeof(float));
  mpi.Send(buf.data(), buf.size(), 0, kTagFrame);
}

Image RecvImage(const MpiSession& mpi, int source, int width, int height, int channels,
                int* frame) {
  // Every pixel comes from the message (one of another size is refused below).
  Image img = Image::Uninitialized(width, height, channels);
  int32_t head[4] = {0, 0, 0, 0};
  std::vector<char> buf(sizeof head + img.pixels.size() * sizeof(float));
  mpi.Recv(buf.data(), buf.size(), source, kTagFrame);
  std::memcpy(head, buf.data(), sizeof head);
  if (head[1] != width || head[2] != height || head[3] != channels)
    throw std::runtime_error("MPI: rank " + std::to_string(source) + " sent a " +
                             std::to_string(head[1]) + "x" + std::to_string(head[2]) +
                             " frame where " + std::to_string(width) + "x" +
                             std::to_string(height) + " was expected");
  std::memcpy(img.pixels.data(), buf.data() + sizeof head, img.pixels.size() * sizeof(float));
  *frame = head[0];
  return img;
}

}  // namespace csgrt

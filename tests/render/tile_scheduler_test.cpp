// The tile scheduler: every tile once, worker indices unique while they run, and the hold that
// keeps all but one worker waiting while another process needs a core.
#include "render/tile_scheduler.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace csgrt {
namespace {

TEST(TileScheduler, EveryTileOnceOnDistinctWorkers) {
  constexpr size_t kTiles = 500;
  constexpr int kThreads = 3;
  std::vector<std::atomic<int>> calls(kTiles);
  std::vector<std::atomic<int>> busy(kThreads);
  std::atomic<bool> shared{false};
  ForEachTile(kTiles, kThreads, [&](size_t i, int worker) {
    ASSERT_GE(worker, 0);
    ASSERT_LT(worker, kThreads);
    if (busy[worker].fetch_add(1) != 0) shared = true;  // two calls on one worker at once
    calls[i].fetch_add(1);
    busy[worker].fetch_sub(1);
  });
  EXPECT_FALSE(shared);
  for (size_t i = 0; i < kTiles; ++i) EXPECT_EQ(calls[i].load(), 1) << "tile " << i;
}

TEST(TileScheduler, HeldWorkersWaitAndOneWorkerDoesEverything) {
  constexpr size_t kTiles = 200;
  std::atomic<int> tilesOnOthers{0}, tiles{0};
  int firstWorker = -1;
  std::atomic<int> holds{0};
  // Held for good: one worker must still finish every tile, and the call return.
  ForEachTile(
      kTiles, 2,
      [&](size_t, int worker) {
        if (tiles.fetch_add(1) == 0) firstWorker = worker;
        if (worker != 0) tilesOnOthers.fetch_add(1);
      },
      [&](int) {
        holds.fetch_add(1);
        return true;
      });
  EXPECT_EQ(tiles.load(), static_cast<int>(kTiles));
  EXPECT_EQ(tilesOnOthers.load(), 0);
  EXPECT_EQ(firstWorker, 0);
}

TEST(TileScheduler, ReleasedWorkersJoinIn) {
  constexpr size_t kTiles = 400;
  std::atomic<bool> released{false};
  std::atomic<int> tilesOnOthers{0};
  std::atomic<int> tiles{0};
  ForEachTile(
      kTiles, 2,
      [&](size_t, int worker) {
        if (tiles.fetch_add(1) == 20) released = true;  // the other process is done
        if (worker != 0) tilesOnOthers.fetch_add(1);
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      },
      [&](int waitMs) {
        if (!released) std::this_thread::sleep_for(std::chrono::milliseconds(waitMs));
        return !released.load();
      });
  EXPECT_EQ(tiles.load(), static_cast<int>(kTiles));
  EXPECT_GT(tilesOnOthers.load(), 0);  // the second worker took tiles once released
}

}  // namespace
}  // namespace csgrt

#include "render/tile_scheduler.h"

#if defined(__SANITIZE_THREAD__)
#define CSGRT_TILES_ON_STD_THREADS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CSGRT_TILES_ON_STD_THREADS 1
#endif
#endif

#include <atomic>

#ifdef CSGRT_TILES_ON_STD_THREADS
#include <thread>
#include <vector>
#else
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

#include <tbb/info.h>

namespace csgrt {

int DefaultThreadCount() { return tbb::info::default_concurrency(); }

namespace {

// One thread's share: tiles from the counter until none is left. The first worker never holds.
void TakeTiles(std::atomic<size_t>& next, size_t count, int worker,
               const std::function<void(size_t, int)>& tile, const std::function<bool(int)>& hold) {
  constexpr int kHoldPollMs = 2;
  if (worker > 0 && hold)
    while (next.load(std::memory_order_relaxed) < count && hold(kHoldPollMs)) {
    }
  for (size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) tile(i, worker);
}

}  // namespace

#ifdef CSGRT_TILES_ON_STD_THREADS

void ForEachTile(size_t count, int threads, const std::function<void(size_t, int)>& tile,
                 const std::function<bool(int)>& hold) {
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w)
    pool.emplace_back([&, w] { TakeTiles(next, count, w, tile, hold); });
  TakeTiles(next, count, 0, tile, hold);
  for (std::thread& t : pool) t.join();
}

#else

void ForEachTile(size_t count, int threads, const std::function<void(size_t, int)>& tile,
                 const std::function<bool(int)>& hold) {
  // global_control lifts TBB's default worker limit (the core count) when more threads are
  // asked for; the arena keeps this render to exactly that many, and its slot index names the
  // worker (unique among the arena's threads at any moment).
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<size_t>(threads));
  tbb::task_arena arena(threads);
  std::atomic<size_t> next{0};
  arena.execute([&] {
    // One task per thread; a thread that runs two of them finds no tile left in the second.
    tbb::parallel_for(
        0, threads,
        [&](int) {
          TakeTiles(next, count, tbb::this_task_arena::current_thread_index(), tile, hold);
        },
        tbb::simple_partitioner());
  });
}

#endif

}  // namespace csgrt

#include "render/tile_scheduler.h"

#if defined(__SANITIZE_THREAD__)
#define CSGRT_TILES_ON_STD_THREADS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CSGRT_TILES_ON_STD_THREADS 1
#endif
#endif

#ifdef CSGRT_TILES_ON_STD_THREADS
#include <atomic>
#include <thread>
#include <vector>
#else
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

#include <tbb/info.h>

namespace csgrt {

int DefaultThreadCount() { return tbb::info::default_concurrency(); }

#ifdef CSGRT_TILES_ON_STD_THREADS

void ForEachTile(size_t count, int threads, const std::function<void(size_t, int)>& tile) {
  std::atomic<size_t> next{0};
  auto work = [&](int worker) {
    for (size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) tile(i, worker);
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
}

#else

void ForEachTile(size_t count, int threads, const std::function<void(size_t, int)>& tile) {
  // global_control lifts TBB's default worker limit (the core count) when more threads are
  // asked for; the arena keeps this render to exactly that many, and its slot index names the
  // worker (unique among the arena's threads at any moment).
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<size_t>(threads));
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, count, 1),
        [&](const tbb::blocked_range<size_t>& range) {
          const int worker = tbb::this_task_arena::current_thread_index();
          for (size_t i = range.begin(); i != range.end(); ++i) tile(i, worker);
        },
        tbb::simple_partitioner());
  });
}

#endif

}  // namespace csgrt

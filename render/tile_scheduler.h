// Runs a render's tiles on a pool of threads.
//
// Release builds schedule them over TBB (work stealing, one task per tile). ThreadSanitizer
// builds run the same tile code on plain std::threads that take tiles from an atomic counter:
// Debian's libtbb is not built with -fsanitize=thread, so TSan cannot see TBB's hand-off of a
// task to a worker and reports it as a race on TBB's own task objects, while std::thread's start,
// join and atomics are all visible to it. The TSan lane thus checks every access of the tile code
// (scratch, image, counters, cancellation) exactly, with no suppression.
#pragma once

#include <cstddef>
#include <functional>

namespace csgrt {

// The thread count a render uses when none is asked for: the machine's.
int DefaultThreadCount();

// Calls tile(index, worker) once for every index in [0, count), on `threads` threads; worker is
// in [0, threads) and no two calls with the same worker run at once, so worker-indexed scratch
// needs no locking. Returns when every call has returned.
void ForEachTile(size_t count, int threads, const std::function<void(size_t, int)>& tile);

}  // namespace csgrt

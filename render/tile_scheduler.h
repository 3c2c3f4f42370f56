// Runs a render's tiles on a pool of threads.
//
// Every thread takes the next tile from an atomic counter (tiles are coarse, so this balances as
// well as work stealing, and a thread that joins late just takes what is left). Release builds
// run the threads in a TBB arena; ThreadSanitizer builds run the same loop on plain std::threads:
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
// hold, when set: workers other than one wait while hold(waitMs) returns true and tiles remain
// (it may block for up to waitMs): another process needs a core for work the whole run waits for.
void ForEachTile(size_t count, int threads, const std::function<void(size_t, int)>& tile,
                 const std::function<bool(int)>& hold = nullptr);

}  // namespace csgrt

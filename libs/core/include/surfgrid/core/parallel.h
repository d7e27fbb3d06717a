// The one way work is split across threads in surfgrid (DESIGN.md "Threads": results do not
// depend on the thread count).
//
// parallel_for(count, threads, body): body(k) for every k in [0, count), items handed out one at
// a time to up to `threads` threads (0: std::thread::hardware_concurrency()); each item writes its
// own slot, so the result is the same for any thread count. An exception from body stops nothing
// else; the one of the lowest item is rethrown on the caller's thread once all have finished.
// parallel_blocks(count, block, threads, body): body(b, first, last) over [0, count) in fixed
// blocks of `block` items; the blocks do not depend on the thread count, so per-block results
// combined in block order give the same bits for any --threads.
// Cost: one thread start per thread; a single item (or block) runs on the caller's thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace sg {

inline int thread_count(int requested, size_t items) {
  const int t = requested > 0 ? requested : int(std::max(1u, std::thread::hardware_concurrency()));
  return int(std::max<size_t>(1, std::min<size_t>(size_t(t), items)));
}

template <class Body> void parallel_for(size_t count, int threads, const Body& body) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t k; (k = next++) < count;) try {
        body(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < thread_count(threads, count); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

template <class Body>
void parallel_blocks(size_t count, size_t block, int threads, const Body& body) {
  const size_t blocks = (count + block - 1) / block;
  parallel_for(blocks, threads,
               [&](size_t b) { body(b, b * block, std::min(count, (b + 1) * block)); });
}

} // namespace sg

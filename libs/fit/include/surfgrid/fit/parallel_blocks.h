// parallel_blocks: run body(first, last) over [0, count) in fixed blocks of `block` items on up to
// `threads` threads (0 = std::thread::hardware_concurrency()).
//
// The blocks do not depend on the thread count, so a per-block result combined in block order
// gives the same bits for any --threads. The body must not throw (it runs on worker threads).
// Cost: one thread start per thread; below two blocks everything runs on the caller's thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace sg::fit {

template <class Body>
void parallel_blocks(size_t count, size_t block, int threads, const Body& body) {
  const size_t blocks = (count + block - 1) / block;
  int t = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  t = int(std::min<size_t>(size_t(t), blocks));
  if (t <= 1) {
    for (size_t b = 0; b < blocks; ++b) body(b, b * block, std::min(count, (b + 1) * block));
    return;
  }
  std::atomic<size_t> next{0};
  auto work = [&]() {
    for (size_t b; (b = next++) < blocks;) body(b, b * block, std::min(count, (b + 1) * block));
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
}

} // namespace sg::fit

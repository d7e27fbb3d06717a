// parallel_for / parallel_blocks: every item once, results independent of the thread count, and
// the lowest item's exception rethrown on the caller's thread after every thread has finished.
#include "surfgrid/core/parallel.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <numeric>
#include <stdexcept>
#include <string>

TEST_CASE("parallel_for runs every item once, whatever the thread count", "[core]") {
  for (int threads : {0, 1, 2, 7}) {
    std::vector<int> seen(1000, 0);
    sg::parallel_for(seen.size(), threads, [&](size_t k) { seen[k] += int(k); });
    for (size_t k = 0; k < seen.size(); ++k) CHECK(seen[k] == int(k));
  }
  sg::parallel_for(0, 2, [](size_t) { FAIL("no item"); });
}

TEST_CASE("parallel_blocks gives the same per-block sums for any thread count", "[core]") {
  std::vector<double> values(10007);
  for (size_t k = 0; k < values.size(); ++k) values[k] = 1.0 / double(k + 1);
  auto sums = [&](int threads) {
    std::vector<double> out((values.size() + 255) / 256, 0.0);
    sg::parallel_blocks(values.size(), 256, threads, [&](size_t b, size_t first, size_t last) {
      out[b] = std::accumulate(values.begin() + long(first), values.begin() + long(last), 0.0);
    });
    return out;
  };
  CHECK(sums(1) == sums(2));
  CHECK(sums(1) == sums(5));
}

TEST_CASE("parallel_for rethrows the lowest item's exception after all items ran", "[core]") {
  std::atomic<int> ran{0};
  try {
    sg::parallel_for(100, 2, [&](size_t k) {
      ++ran;
      if (k == 13 || k == 71) throw std::runtime_error("item " + std::to_string(k));
    });
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "item 13");
  }
  CHECK(ran == 100);
}

#include "core/thread_pool.h"

#include <doctest/doctest.h>

#include <atomic>
#include <vector>

TEST_CASE("Thread pool: every index runs exactly once, for any pool size and many loops in a row") {
  for (unsigned threads : {1u, 2u, 3u, 8u}) {
    pbgi::ThreadPool pool(threads);
    CHECK(pool.size() == threads);
    for (int round = 0; round < 50; ++round) {
      std::vector<std::atomic<int>> hits(257);
      std::atomic<unsigned> bad_worker{0};
      pool.parallel_for(hits.size(), [&](std::size_t i, unsigned worker) {
        hits[i]++;
        if (worker >= threads) bad_worker++;
      });
      for (auto& h : hits) CHECK(h.load() == 1);
      CHECK(bad_worker.load() == 0);
    }
    pool.parallel_for(0, [](std::size_t, unsigned) { FAIL("called for an empty range"); });
  }
}

#include "core/memory_budget.h"

#include <doctest/doctest.h>

using namespace pbgi;

namespace {

constexpr std::uint64_t kMiB = 1ull << 20, kGiB = 1ull << 30;

// The budget and held bytes of one test, restored after it.
struct BudgetScope {
  BudgetScope(std::uint64_t budget, std::uint64_t held) {
    memory::set_budget(budget);
    memory::set_held(held);
  }
  ~BudgetScope() {
    memory::set_budget(0);
    memory::set_held(0);
    memory::keep_frame_state(false);
  }
};

}  // namespace

TEST_CASE("Memory budget: the default is half of physical memory") {
  CHECK(memory::physical_memory() > 256 * kMiB);
  CHECK(memory::default_budget() == memory::physical_memory() / 2);
  memory::set_budget(0);
  CHECK(memory::budget() == memory::default_budget());
}

TEST_CASE("Memory budget: require adds the held bytes and throws OverBudget naming the input") {
  BudgetScope scope(kGiB, 256 * kMiB);
  CHECK_NOTHROW(memory::require(768 * kMiB, "scene.gltf: fits exactly"));
  try {
    memory::require(768 * kMiB + 1, "scene.gltf: 40000000 triangles");
    FAIL("not thrown");
  } catch (const memory::OverBudget& e) {
    CHECK(std::string(e.what()) == "scene.gltf: 40000000 triangles needs about 1 GB, over the memory budget of 1 GB (--max-memory)");
  }
  CHECK_THROWS_AS(memory::require(2 * kGiB, "x"), InputError);  // an OverBudget is an InputError
}

TEST_CASE("Memory budget: gigabytes has three significant digits, whole numbers from 1000 on") {
  CHECK(memory::gigabytes(3 * kGiB / 2) == "1.5 GB");
  CHECK(memory::gigabytes(100 * kMiB) == "0.0977 GB");
  CHECK(memory::gigabytes(6009 * kGiB) == "6009 GB");
}

TEST_CASE("Memory budget: the cost model is at or above the peaks it was measured on") {
  // Maximum resident sets (/usr/bin/time -v, --threads 2) of the runs core/memory_budget.cpp names.
  auto at_least = [](std::uint64_t estimate, std::uint64_t measured_kib) { return estimate >= measured_kib * 1024; };
  CHECK(at_least(memory::frame_bytes(64, 64, false), 138360));  // the Cornell box (the base)
  CHECK(at_least(memory::frame_bytes(64, 64, false) + memory::scene_bytes(528291, 1040409), 533732));
  CHECK(at_least(memory::frame_bytes(1920, 1080, false) + memory::scene_bytes(528291, 1040409), 674496));
  CHECK(at_least(memory::frame_bytes(64, 64, false) + memory::scene_bytes(1200000, 400000), 678240));
  CHECK(at_least(memory::frame_bytes(1920, 1080, true), 674188));  // the per-pixel GI floor
  CHECK(at_least(memory::frame_bytes(64, 64, false) + memory::sample_bytes(200000), 248452));
  CHECK(at_least(memory::frame_bytes(64, 64, false) + memory::tessellation_bytes(135200, 262144), 280000));
  BudgetScope scope(0, 0);
  CHECK(at_least(memory::frame_bytes(64, 64, false) + memory::scene_bytes(1200000, 400000), 719912));  // two frames
  memory::keep_frame_state(true);
  CHECK(at_least(memory::frame_bytes(64, 64, false) + memory::scene_bytes(1200000, 400000), 935936));  // --coherence
  // And not far above them: the budget should not turn away what fits.
  CHECK(memory::frame_bytes(64, 64, false) + memory::scene_bytes(1200000, 400000) < 935936ull * 1024 * 5 / 4);
}

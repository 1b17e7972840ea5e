// tessellate_bench: how long OpenSubdiv takes on a cage: building the topology (once per cage),
// uniform refinement of the control points, Bfr limit tessellation at several rates, and one
// frame of a deforming cage (new positions, tessellation and the cage's GI maps,
// scenes/subdivision/cage_gi_builder.h) with the cached topology against building it anew, and
// that frame's tessellation on 1 and 2 threads.
// Prints the median of a few runs per figure; not a test.
//   build/bench/tessellate_bench [CAGE.obj ...]   [tests/assets/opensubdiv/shapes/catmark_pawn.obj]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/thread_pool.h"
#include "scenes/subdivision/cage_gi_builder.h"
#include "scenes/subdivision/limit_tessellation.h"
#include "scenes/subdivision/obj_cage.h"

namespace sd = pbgi::scenes::subdivision;

namespace {

double median_ms(int runs, const std::function<void()>& work) {
  std::vector<double> ms;
  for (int r = 0; r < runs; ++r) {
    auto start = std::chrono::steady_clock::now();
    work();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> cages(argv + 1, argv + argc);
  if (cages.empty()) cages.push_back(PBGI_ASSETS_DIR "/opensubdiv/shapes/catmark_pawn.obj");
  try {
    for (const std::string& path : cages) {
      const sd::Cage cage = sd::read_obj_cage_file(path, [](const std::string&) {});
      std::printf("%s: %zu vertices, %d faces\n", path.c_str(), cage.positions.size(), cage.face_count());
      std::printf("  topology (Far::TopologyRefiner, once per cage): %.3f ms\n", median_ms(5, [&] { sd::SubdivisionSurface s(cage); }));
      const sd::SubdivisionSurface surface(cage);
      for (int level = 1; level <= 3; ++level) {
        std::size_t faces = 0;
        const double ms = median_ms(5, [&] { faces = surface.refine_uniform(level).face_sizes.size(); });
        std::printf("  uniform refinement level %d: %8zu faces  %8.3f ms\n", level, faces, ms);
      }
      for (int rate : {2, 4, 8, 16}) {
        const sd::EdgeRates rates = sd::uniform_edge_rates(surface, rate);
        std::size_t triangles = 0;
        const double ms = median_ms(5, [&] { triangles = sd::tessellate_limit(surface, rates).triangle_count(); });
        std::printf("  limit tessellation rate %2d: %8zu triangles  %8.3f ms  (%.1f Mtri/s)\n", rate, triangles, ms,
                    static_cast<double>(triangles) / ms * 1e-3);
      }
      // A deforming cage: frame f squashes it by a different factor; the topology is either
      // the cached one (new positions only) or built again from the deformed cage.
      sd::SubdivisionSurface cached(cage);
      for (int level = 1; level <= 4; ++level) {
        const int rate = 1 << level;
        const sd::EdgeRates rates = sd::uniform_edge_rates(cached, rate);
        int frame = 0;
        auto deformed = [&] {
          sd::Cage c = cage;
          const double squash = 1.0 - 0.01 * (++frame % 16);
          for (pbgi::dvec3& p : c.positions) p.z *= squash;
          return c;
        };
        std::size_t triangles = 0, samples = 0;
        const double reuse_ms = median_ms(5, [&] {
          cached.set_positions(deformed().positions);
          const sd::TessellatedMesh mesh = sd::tessellate_limit(cached, rates);
          samples = sd::build_cage_gi(cached, mesh).samples.size();
          triangles = mesh.triangle_count();
        });
        const double scratch_ms = median_ms(5, [&] {
          const sd::SubdivisionSurface fresh(deformed());
          sd::build_cage_gi(fresh, sd::tessellate_limit(fresh, rates));
        });
        std::printf("  deforming frame, level %d (rate %2d): %8zu triangles, %zu cage samples  cached topology %8.3f ms  from scratch %8.3f ms\n",
                    level, rate, triangles, samples, reuse_ms, scratch_ms);
      }
      // The deforming frame's tessellation alone (new positions, then Bfr), on 1 and 2 threads.
      pbgi::ThreadPool two(2);
      for (int level = 1; level <= 4; ++level) {
        const sd::EdgeRates rates = sd::uniform_edge_rates(cached, 1 << level);
        std::size_t triangles = 0;
        double ms[2];
        for (int t = 0; t < 2; ++t)
          ms[t] = median_ms(5, [&] {
            sd::Cage c = cage;
            for (pbgi::dvec3& p : c.positions) p.z *= 0.9 + 0.01 * level;
            cached.set_positions(c.positions);
            triangles = sd::tessellate_limit(cached, rates, t == 0 ? nullptr : &two).triangle_count();
          });
        std::printf("  deforming frame tessellation, level %d: %8zu triangles  1 thread %8.3f ms  2 threads %8.3f ms  (%.2fx)\n",
                    level, triangles, ms[0], ms[1], ms[0] / ms[1]);
      }
    }
  } catch (const pbgi::InputError& e) {
    std::fprintf(stderr, "tessellate_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

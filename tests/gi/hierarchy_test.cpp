// The hierarchical solver (gi/hierarchical_solver.h) against brute force (gi/solver.h), the
// cluster tree's invariants (gi/cluster_tree.h), and the properties the talk needs: the same bits
// for any thread count or kernel, and no popping when geometry moves.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/cluster_tree.h"
#include "gi/hierarchical_solver.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "gi_test_util.h"
#include "scenes/default_scene.h"

namespace pbgi::gi {
namespace {

std::vector<Sample> cornell_samples(std::size_t target) {
  const scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  return place_samples(scene, target, scene.lights).samples;
}

// Error of the irradiance along the normal, per channel, relative to the scene's mean (as
// bench/hierarchy_bench.cpp reports it).
struct Error {
  double rms = 0, max = 0;
};
Error error_against(const std::vector<SampleIrradiance>& reference, const std::vector<SampleIrradiance>& approx) {
  double mean = 0;
  for (const auto& r : reference) {
    const vec3 e = received_along_normal(r);
    mean += (std::fabs(e.x) + std::fabs(e.y) + std::fabs(e.z)) / 3.0;
  }
  mean /= static_cast<double>(reference.size());
  Error out;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const vec3 d = received_along_normal(approx[i]) - received_along_normal(reference[i]);
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(d[c]) / mean;
      out.rms += e * e;
      out.max = std::max(out.max, e);
    }
  }
  out.rms = std::sqrt(out.rms / (3.0 * static_cast<double>(reference.size())));
  return out;
}

bool same_bits(const std::vector<SampleIrradiance>& a, const std::vector<SampleIrradiance>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) {
           for (int k = 0; k < 3; ++k)
             for (int c = 0; c < 3; ++c)
               if (std::bit_cast<std::uint32_t>(x.ir[k][c]) != std::bit_cast<std::uint32_t>(y.ir[k][c])) return false;
           return true;
         });
}

TEST_CASE("Hierarchy: with error 0 every cluster is opened and the result is brute force's") {
  const std::vector<Sample> samples = cornell_samples(1000);
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 4;
  options.hierarchy.error = 0.0f;
  const SolveResult brute = solve(samples, options, pool);
  const SolveResult tree = HierarchicalSolver().solve(samples, options, pool);
  const Error e = error_against(brute.irradiance, tree.irradiance);
  MESSAGE("error 0: RMS " << 100 * e.rms << " %, max " << 100 * e.max << " %");
  CHECK(e.max < 5e-5);  // only the order of the float sums differs (the cut's, level by level)
}

TEST_CASE("Hierarchy: at the default setting the RMS error on the default scene is at most 1 %") {
  const std::vector<Sample> samples = cornell_samples(4096);
  ThreadPool pool(2);
  const SolveOptions options;
  const SolveResult brute = solve(samples, options, pool);
  HierarchicalSolver solver;
  const SolveResult tree = solver.solve(samples, options, pool);
  const Error e = error_against(brute.irradiance, tree.irradiance);
  MESSAGE("default scene, " << samples.size() << " samples, error " << options.hierarchy.error << ": RMS "
                            << 100 * e.rms << " %, max " << 100 * e.max << " %");
  CHECK(e.rms <= 0.01);
  CHECK(e.max <= 0.08);
  // A finer setting is closer: the error parameter means what it says
  SolveOptions finer = options;
  finer.hierarchy.error = options.hierarchy.error / 2;
  const Error e_finer = error_against(brute.irradiance, HierarchicalSolver().solve(samples, finer, pool).irradiance);
  CHECK(e_finer.rms < e.rms / 2);
}

TEST_CASE("Hierarchy: group dependencies weight whole subtrees exactly as brute force weights samples") {
  const std::vector<Sample> samples = test::with_groups(cornell_samples(1200), 3);
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 3;
  options.dependencies = test::mixed_dependencies();
  const SolveResult brute = solve(samples, options, pool);
  options.hierarchy.error = 0.0f;
  const Error exact = error_against(brute.irradiance, HierarchicalSolver().solve(samples, options, pool).irradiance);
  CHECK(exact.max < 5e-5);  // the order of the float sums differs
  options.hierarchy = HierarchyOptions{};
  const SolveResult tree = HierarchicalSolver().solve(samples, options, pool);
  const Error e = error_against(brute.irradiance, tree.irradiance);
  MESSAGE("groups, default error: RMS " << 100 * e.rms << " %, max " << 100 * e.max << " %");
  CHECK(e.rms < 0.02);
}

TEST_CASE("Hierarchy: gather_at other receivers matches brute force's gather_at") {
  const std::vector<Sample> samples = cornell_samples(800);
  std::vector<Sample> receivers = cornell_samples(1500);  // a finer placement of the same scene
  receivers.resize(receivers.size() / 2);
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 3;
  const SolveResult solved = solve(samples, options, pool);
  const std::vector<SampleIrradiance> brute = gather_at(receivers, samples, solved.irradiance, pool);
  for (float error : {0.0f, HierarchyOptions{}.error}) {
    CAPTURE(error);
    options.hierarchy.error = error;
    HierarchicalSolver solver;
    solver.solve(samples, options, pool);  // builds the tree gather_at uses
    const Error e = error_against(brute, solver.gather_at(receivers, samples, solved.irradiance, options, pool));
    CHECK(e.rms < (error == 0.0f ? 1e-6 : 0.01));
  }
}

TEST_CASE("Hierarchy: the same bits for any thread count and either kernel build") {
  std::vector<Sample> samples = cornell_samples(1500);
  for (const bool parts : {false, true}) {
    CAPTURE(parts);
    if (parts)  // two groups, each with a static and a moving part
      for (std::size_t i = 0; i < samples.size(); ++i) samples[i].group = (i / 100) % 2, samples[i].moves = (i / 70) % 2;
    SolveOptions options;
    options.fixed_iterations = 3;
    if (parts) options.dependencies = GroupDependencies::uniform(2), options.dependencies.weight[1] = 0.25f;
    ThreadPool one(1), three(3);
    const SolveResult a = HierarchicalSolver().solve(samples, options, one);
    const SolveResult b = HierarchicalSolver().solve(samples, options, three);
    CHECK(same_bits(a.irradiance, b.irradiance));
    for (int width : {4, 8, 16}) {  // the generic (SSE2) build, AVX2, AVX-512VL (where the CPU has them)
      CAPTURE(width);
      options.vector_width = width;
      HierarchicalSolver solver;
      const SolveResult c = solver.solve(samples, options, three);
      CHECK(solver.tree().parts().size() == (parts ? 4 : 1));
      CHECK(same_bits(a.irradiance, c.irradiance));
    }
  }
}

TEST_CASE("Hierarchy: a far cluster's term is exact to second order (its error falls as the cube of the distance)") {
  // A flat square of 16 x 16 small disks whose radiance grows across it (a first moment) and
  // which spreads over its area (a second): seen from far enough that the root alone stands for
  // them, the plain far field is off by the first order in size / distance, the second-order term
  // (gi/hierarchy.h) by the third, so each doubling of the distance divides its error by about 8
  // (the plain term's by 2, without the spread's part by 4). The square's moments are exactly
  // what the term assumes (one normal, an isotropic spread in its plane, one radiance weight).
  constexpr int kSide = 16;
  constexpr float kHalf = 0.5f;  // the square spans [-kHalf, kHalf]^2
  const float spacing = 2.0f * kHalf / kSide;
  std::vector<Sample> samples;
  std::vector<SampleIrradiance> irradiance;
  for (int i = 0; i < kSide; ++i)
    for (int j = 0; j < kSide; ++j) {
      Sample s;
      const auto at = [&](int k) { return -kHalf + spacing * (static_cast<float>(k) + 0.5f); };
      s.position = vec3(at(i), at(j), 0.0f);
      s.area = 0.5f * spacing * spacing;
      s.reflectance = vec3(0.5f);
      samples.push_back(s);
      // B+ = rho R: the radiance grows along x from 0.2 to 1.8 (about 1)
      SampleIrradiance r;
      r.ir[0] = r.ir[1] = r.ir[2] = vec3(2.0f + 1.6f * s.position.x / kHalf);
      irradiance.push_back(r);
    }
  ClusterTree tree;
  tree.build(samples, 1);
  const GroupDependencies dependencies;
  HierarchyOptions exact_options;
  exact_options.error = 0.0f;
  HierarchicalEmitters far(tree, samples, HierarchyOptions{}, dependencies);
  HierarchicalEmitters exact(tree, samples, exact_options, dependencies);
  far.set_radiance(irradiance);
  exact.set_radiance(irradiance);
  // Receivers facing the square's centre from directions up to 50 degrees off its normal, and
  // their error relative to the exact gather, at distances of 3, 6 and 12 times its half-diagonal
  const float radius = tree.nodes()[0].radius;
  double error[3] = {0, 0, 0};
  for (int d = 0; d < 3; ++d) {
    const float distance = 3.0f * radius * static_cast<float>(1 << d);
    std::vector<Sample> receivers;
    for (const float tilt : {0.0f, 0.5f, 0.9f})
      for (const float turn : {0.0f, 1.3f, 2.6f, 4.0f, 5.2f}) {
        const vec3 direction(std::sin(tilt) * std::cos(turn), std::sin(tilt) * std::sin(turn), std::cos(tilt));
        Sample s;
        s.position = distance * direction;
        s.normal = -direction;
        s.tangent = glm::normalize(glm::cross(vec3(0.3f, 0.7f, 0.2f), s.normal));
        s.bitangent = glm::cross(s.normal, s.tangent);
        receivers.push_back(s);
      }
    for (std::size_t first = 0; first < receivers.size(); first += far.packet_size()) {
      const std::span<const Sample> packet =
          std::span<const Sample>(receivers).subspan(first, std::min(far.packet_size(), receivers.size() - first));
      SampleIrradiance approximate[kPacketSize], reference[kPacketSize];
      far.gather_packet(packet, approximate);
      exact.gather_packet(packet, reference);
      // (Used whole: the root's cut is itself alone)
      PacketCut cut;
      far.find_cut(packet, cut);
      CHECK(cut.clusters.size() == 1);
      CHECK(cut.leaves.empty());
      for (std::size_t l = 0; l < packet.size(); ++l)
        for (int k = 0; k < 3; ++k) {
          const double e = std::fabs(approximate[l].ir[k].x / reference[l].ir[k].x - 1.0);
          error[d] = std::max(error[d], e);
        }
    }
  }
  MESSAGE("largest relative error at 3, 6, 12 half-diagonals: " << error[0] << ", " << error[1] << ", " << error[2]);
  CHECK(error[0] < 0.01);
  CHECK(error[0] > 6.0 * error[1]);
  CHECK(error[1] > 6.0 * error[2]);
}

TEST_CASE("Hierarchy: a receiver at a cluster's centre uses its children, and gets brute force's gather") {
  // (r2 = 0 there: the weight's horizon ramps divide by the distance, cluster_weight. A NaN can
  // only arise for an exactly flat cluster and a receiver in its plane, where every member's
  // term is 0 anyway; here the ramps see infinities, which must still give the children)
  const std::vector<Sample> samples = cornell_samples(800);
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 3;
  const SolveResult solved = solve(samples, options, pool);
  HierarchicalSolver solver;
  solver.solve(samples, options, pool);
  std::vector<Sample> receivers;
  for (const ClusterNode& node : solver.tree().nodes()) {
    if (node.count < 4) continue;
    Sample s;
    s.position = node.centre;
    // (A frame around the cluster's normal)
    s.normal = node.normal;
    const vec3 side = std::fabs(s.normal.x) < 0.9f ? vec3(1.0f, 0.0f, 0.0f) : vec3(0.0f, 1.0f, 0.0f);
    s.tangent = glm::normalize(glm::cross(side, s.normal));
    s.bitangent = glm::cross(s.normal, s.tangent);
    s.area = 1e-4f;
    receivers.push_back(s);
  }
  REQUIRE(receivers.size() > 50);  // (73 with leaves of 32)
  const std::vector<SampleIrradiance> brute = gather_at(receivers, samples, solved.irradiance, pool);
  const std::vector<SampleIrradiance> tree = solver.gather_at(receivers, samples, solved.irradiance, options, pool);
  std::size_t finite = 0;
  for (const SampleIrradiance& r : tree) finite += std::isfinite(r.ir[0][0] + r.ir[1][1] + r.ir[2][2]) ? 1 : 0;
  CHECK(finite == receivers.size());
  CHECK(error_against(brute, tree).rms < 0.02);
}

TEST_CASE("Hierarchy: the clusters' radiance, summed on several threads, is the same bits as on one, up to the root") {
  // (HierarchicalEmitters::set_radiance shares the tree among threads, then sums the nodes above
  // the shares; receivers far away use those top clusters, which nearer ones never do)
  const std::vector<Sample> samples = cornell_samples(1500);
  ThreadPool one(1), three(3);
  SolveOptions options;
  options.fixed_iterations = 2;
  const SolveResult solved = solve(samples, options, one);
  std::vector<Sample> far;
  for (float d : {2.0f, 4.0f, 8.0f, 16.0f, 32.0f})
    for (float x : {-0.5f, 0.0f, 0.5f}) {
      Sample s;
      s.position = vec3(x * d, 0.5f, d);  // in front of the box, facing it
      s.normal = vec3(0.0f, 0.0f, -1.0f), s.tangent = vec3(1.0f, 0.0f, 0.0f), s.bitangent = vec3(0.0f, -1.0f, 0.0f);
      s.area = 1e-4f;
      far.push_back(s);
    }
  HierarchicalSolver solver;
  solver.solve(samples, options, one);
  const std::vector<SampleIrradiance> a = solver.gather_at(far, samples, solved.irradiance, options, one);
  const std::vector<SampleIrradiance> b = solver.gather_at(far, samples, solved.irradiance, options, three);
  CHECK(same_bits(a, b));
  // (They see the box: its walls' backs, which send their negative light)
  for (const SampleIrradiance& r : a) CHECK(r.ir[0][0] < 0.0f);
}

TEST_CASE("Hierarchy: packet cuts are kept while the geometry stays, and change no bit") {
  std::vector<Sample> samples = cornell_samples(1500);
  SolveOptions options;
  options.fixed_iterations = 2;
  ThreadPool pool(2);
  HierarchicalSolver solver;
  const SolveResult first = solver.solve(samples, options, pool);
  CHECK(solver.cut_finds() == 1);
  CHECK(solver.cut_memory_bytes() > 0);

  // Same geometry, other radiance (brighter reflectance, a warm start): the cuts are reused, and
  // the result is that of a solver that finds them afresh
  for (Sample& s : samples) s.reflectance *= 0.5f;
  const SolveResult reused = solver.solve(samples, options, pool, {}, first.irradiance);
  CHECK(solver.cut_finds() == 1);
  CHECK(solver.cut_reuses() == 1);
  CHECK(same_bits(reused.irradiance, HierarchicalSolver().solve(samples, options, pool, {}, first.irradiance).irradiance));

  CHECK(solver.scaling_reuses() == 0);  // the reflectance changed: the row scaling is measured again
  // Nothing changed: the row scaling is kept too, with the same bits as measuring it again
  const SolveResult again = solver.solve(samples, options, pool, {}, first.irradiance);
  CHECK(solver.cut_reuses() == 2);
  CHECK(solver.scaling_reuses() == 1);
  CHECK(same_bits(again.irradiance, reused.irradiance));

  // A sample moves: found again. A dependency's weight changes: kept (the weight scales the
  // sums, not the cut), the row scaling measured again; it falls to 0: found again
  samples[17].position.x += 1e-3f;
  const SolveResult moved = solver.solve(samples, options, pool);
  CHECK(solver.cut_finds() == 2);
  CHECK(same_bits(moved.irradiance, HierarchicalSolver().solve(samples, options, pool).irradiance));
  options.dependencies = GroupDependencies::uniform(1);
  options.dependencies.weight[0] = 0.5f;
  const SolveResult half = solver.solve(samples, options, pool);
  CHECK(solver.cut_finds() == 2);
  CHECK(solver.cut_reuses() == 3);
  CHECK(solver.scaling_reuses() == 1);
  CHECK(same_bits(half.irradiance, HierarchicalSolver().solve(samples, options, pool).irradiance));
  options.dependencies.weight[0] = 0.0f;
  const SolveResult none = solver.solve(samples, options, pool);
  CHECK(solver.cut_finds() == 3);
  CHECK(same_bits(none.irradiance, HierarchicalSolver().solve(samples, options, pool).irradiance));
  options.hierarchy.error = 0.3f;
  solver.solve(samples, options, pool);
  CHECK(solver.cut_finds() == 4);
}

TEST_CASE("Hierarchy: when one part moves, the cuts into the others are kept, with the bits of finding every cut") {
  // The Cornell box with its tall block animated (its own part of the tree), 1 500 samples
  scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  REQUIRE(scene.primitives.size() == 8);
  scene.primitives[6].animated = true;  // tall_block (nodes: floor, ceiling, 3 walls, 2 blocks, light)
  std::vector<Sample> samples = place_samples(scene, 1500, scene.lights).samples;
  const std::size_t moving = std::count_if(samples.begin(), samples.end(), [](const Sample& s) { return s.moves; });
  CHECK(moving > 50);
  CHECK(moving < samples.size() / 4);
  SolveOptions options;
  options.fixed_iterations = 2;
  ThreadPool pool(2), one(1);
  // (`serial` does what `solver` does on one thread: the parts' refits of the tree and the tables
  // run on the pool's threads, the same bits)
  HierarchicalSolver solver, fresh, serial;
  solver.solve(samples, options, pool);
  fresh.solve(samples, options, pool);
  serial.solve(samples, options, one);
  REQUIRE(solver.tree().parts().size() == 2);
  auto solve_both = [&](const char* what) {
    const std::string label = what;
    CAPTURE(label);
    const SolveResult kept = solver.solve(samples, options, pool);
    fresh.forget_cuts();
    const SolveResult found = fresh.solve(samples, options, pool);
    CHECK(fresh.last_cut_counts().kept + fresh.last_cut_counts().partly_found == 0);
    CHECK(same_bits(kept.irradiance, found.irradiance));
    CHECK(same_bits(kept.irradiance, serial.solve(samples, options, one).irradiance));
    return solver.last_cut_counts();
  };
  // The block slides: the static receivers find again only their cuts into the block, the
  // block's own receivers all of theirs
  for (Sample& s : samples)
    if (s.moves) s.position.x += 2e-3f;
  const int part_refits = solver.part_refits();
  const HierarchicalSolver::CutCounts slid = solve_both("the block moved");
  CHECK(solver.part_refits() == part_refits + 1);  // the tree and the tables of the block only
  CHECK(fresh.part_refits() == 0);
  CHECK(slid.partly_found > 0);
  CHECK(slid.found > 0);
  CHECK(slid.found < slid.partly_found);
  CHECK(slid.kept == 0);  // every receiver sees the block (cluster or members)
  // Two groups (the block in group 1): the static room's dependency on the block changes while
  // nothing moves. To 0.5: every cut kept (the weight scales the part's sums); to 0: only the
  // room's packets find their cuts into the block again (now empty)
  for (Sample& s : samples) s.group = s.moves;
  options.dependencies = GroupDependencies::uniform(2);
  solve_both("groups given");
  options.dependencies.weight[0 * 2 + 1] = 0.5f;  // receivers of group 0 on emitters of group 1
  const HierarchicalSolver::CutCounts dimmed = solve_both("a dependency changed");
  CHECK(dimmed.partly_found + dimmed.found == 0);
  options.dependencies.weight[0 * 2 + 1] = 0.0f;
  const HierarchicalSolver::CutCounts cut_off = solve_both("a dependency fell to 0");
  CHECK(cut_off.partly_found > 0);
  CHECK(cut_off.kept > 0);  // the block's receivers
  CHECK(cut_off.found == 0);
  // Nothing changed: every cut kept
  const HierarchicalSolver::CutCounts same = solve_both("nothing changed");
  CHECK(same.kept > 0);
  CHECK(same.partly_found + same.found == 0);
  // The block darkens: every cut is kept, the row sums of its part are summed again (they read
  // the reflectance), the others' kept
  for (Sample& s : samples)
    if (s.moves) s.reflectance *= 0.5f;
  const int scaling_reuses = solver.scaling_reuses();
  const HierarchicalSolver::CutCounts darker = solve_both("the block's reflectance changed");
  CHECK(darker.partly_found + darker.found == 0);
  CHECK(solver.scaling_reuses() == scaling_reuses);  // measured again
}

TEST_CASE("Hierarchy: a one-iteration frame does not keep the cuts of receivers that moved, and the next still frame finds and keeps them, with the same bits") {
  // The coherence mode's frames (gi/hierarchical_solver.cpp, drop_moved_cuts): the tall block
  // moves, then stops
  scenes::Scene scene = scenes::load_default_scene([](const std::string&) {});
  scene.primitives[6].animated = true;
  std::vector<Sample> samples = place_samples(scene, 1500, scene.lights).samples;
  SolveOptions options;
  options.fixed_iterations = 1;
  ThreadPool pool(2);
  // (`fresh` refits the same tree, and finds every cut afresh)
  HierarchicalSolver solver, fresh;
  const SolveResult start = solver.solve(samples, options, pool);
  fresh.solve(samples, options, pool);
  auto frame = [&](const char* what) {
    const std::string label = what;
    CAPTURE(label);
    const SolveResult kept = solver.solve(samples, options, pool, {}, start.irradiance);
    fresh.forget_cuts();
    CHECK(same_bits(kept.irradiance, fresh.solve(samples, options, pool, {}, start.irradiance).irradiance));
    return solver.last_cut_counts();
  };
  for (Sample& s : samples)
    if (s.moves) s.position.x += 2e-3f;
  const HierarchicalSolver::CutCounts moved = frame("the block moved");
  CHECK(moved.found > 0);  // the block's own packets: found whole, not kept
  CHECK(moved.partly_found > 0);
  // Still: the block's packets find their cuts again (kept now), the others keep theirs
  const HierarchicalSolver::CutCounts stopped = frame("the block stopped");
  CHECK(stopped.found == moved.found);
  CHECK(stopped.kept == moved.partly_found);
  const HierarchicalSolver::CutCounts still = frame("still");
  CHECK(still.kept == moved.found + moved.partly_found);
  CHECK(still.found + still.partly_found == 0);
  // With more than one iteration every cut found is kept (its iterations sum it again)
  options.fixed_iterations = 2;
  for (Sample& s : samples)
    if (s.moves) s.position.x += 2e-3f;
  solver.solve(samples, options, pool, {}, start.irradiance);
  const SolveResult after = solver.solve(samples, options, pool, {}, start.irradiance);
  CHECK(solver.last_cut_counts().found + solver.last_cut_counts().partly_found == 0);
  fresh.forget_cuts();
  CHECK(same_bits(after.irradiance, fresh.solve(samples, options, pool, {}, start.irradiance).irradiance));
}

TEST_CASE("Hierarchy: a receiver's gather is the same bits alone as in a packet of its neighbours") {
  // (gi/hierarchy.h: a lane's own weights make its result independent of the other lanes of
  // its packet except for added zeros.) A lone receiver's packet opens only the nodes it needs
  // itself; in a packet of 16 it also visits, with weight 0, every node its neighbours open, and
  // empty lanes and lanes that do not see a part (weight 0) ride along. Any of these leaking
  // into a lane's sums (a -0, a weight not exactly 0, a term of another lane) changes bits here.
  std::vector<Sample> samples = cornell_samples(1500);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i].group = (i / 50) % 2;
  ClusterTree tree;
  tree.build(samples, 2);
  SolveOptions options;
  options.dependencies = GroupDependencies::uniform(2);
  options.dependencies.weight[1] = 0.0f;  // group 0 does not see group 1
  HierarchicalEmitters emitters(tree, samples, options.hierarchy, options.dependencies);
  std::vector<SampleIrradiance> current(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) current[i].ir[0] = current[i].ir[1] = current[i].ir[2] = vec3(0.3f);
  emitters.set_radiance(current);
  std::size_t differ = 0, receivers_checked = 0;
  for (std::size_t first = 0; first < samples.size(); first += 5 * emitters.packet_size()) {
    std::vector<Sample> packet;
    for (std::size_t k = first; k < std::min(samples.size(), first + emitters.packet_size()); ++k)
      packet.push_back(samples[tree.order()[k]]);
    std::vector<SampleIrradiance> together(packet.size()), alone(1);
    emitters.gather_packet(packet, together.data());
    for (std::size_t l = 0; l < packet.size(); ++l) {
      emitters.gather_packet(std::span<const Sample>(&packet[l], 1), alone.data());
      differ += same_bits({together[l]}, alone) ? 0 : 1;
      ++receivers_checked;
    }
  }
  CHECK(receivers_checked > 250);
  CHECK(differ == 0);
}

TEST_CASE("Hierarchy: the direct light over a cut's emitting entries has the bits of the whole cut, and the row sums are the whole gather's along the normal, alone or with the iteration's") {
  // (The solver's row-sum pass and the bounded receivers' direct light, gi/gather_scaling.h.)
  const std::vector<Sample> samples = cornell_samples(1500);
  ClusterTree tree;
  tree.build(samples, 1);
  const SolveOptions options;
  HierarchicalEmitters emitters(tree, samples, options.hierarchy, options.dependencies);
  std::vector<SampleIrradiance> bounce(samples.size());
  for (SampleIrradiance& e : bounce) e.ir[0] = e.ir[1] = e.ir[2] = vec3(0.5f);
  std::size_t lit = 0, differs_with_bounce = 0, packets = 0;
  for (std::size_t first = 0; first < samples.size(); first += emitters.packet_size()) {
    std::vector<Sample> receivers;
    for (std::size_t k = first; k < std::min(samples.size(), first + emitters.packet_size()); ++k)
      receivers.push_back(samples[tree.order()[k]]);
    PacketCut cut;
    emitters.find_cut(receivers, cut);
    std::vector<SampleIrradiance> whole(receivers.size()), emitting(receivers.size());
    emitters.set_radiance(std::vector<SampleIrradiance>(samples.size()));  // R = 0: only emitters radiate
    emitters.set_direct_radiance();                                         // (the same radiance)
    emitters.gather_cut(receivers, cut, whole.data());
    emitters.gather_cut_emitting(receivers, cut, emitting.data());
    CHECK(same_bits(whole, emitting));
    for (const SampleIrradiance& e : whole) lit += received_along_normal(e).x > 0.0f ? 1 : 0;
    // With bounce light the other entries count: the emitting ones alone are not the gather
    emitters.set_radiance(bounce);
    emitters.gather_cut(receivers, cut, whole.data());
    emitters.gather_cut_emitting(receivers, cut, emitting.data(), HierarchicalEmitters::Radiance::solve);
    differs_with_bounce += same_bits(whole, emitting) ? 0 : 1;
    // The row sums: channels 0 and 1 of the whole gather along the normal (channel 2 of their
    // radiance is 0), summed as numbers: the same to rounding; and in one pass with the
    // iteration's gather, the bits of both passes
    emitters.set_unit_radiance();
    std::vector<RowSums> rows(receivers.size()), fused_rows(receivers.size());
    emitters.gather_cut(receivers, cut, whole.data(), HierarchicalEmitters::Radiance::row_sums);
    emitters.gather_cut_row_sums(receivers, cut, rows.data());
    for (std::size_t l = 0; l < receivers.size(); ++l) {
      const vec3 along_normal = received_along_normal(whole[l]);
      CHECK(std::fabs(rows[l].net - along_normal.x) <= 1e-5f * (1.0f + std::fabs(along_normal.x)));
      CHECK(std::fabs(rows[l].absolute - along_normal.y) <= 1e-5f * (1.0f + std::fabs(along_normal.y)));
      CHECK(along_normal.z == 0.0f);
    }
    std::vector<SampleIrradiance> alone(receivers.size()), fused(receivers.size());
    emitters.set_radiance(bounce);
    emitters.gather_cut(receivers, cut, alone.data());
    emitters.gather_cut_with_row_sums(receivers, cut, fused_rows.data(), fused.data());
    CHECK(same_bits(alone, fused));
    for (std::size_t l = 0; l < receivers.size(); ++l) {
      CHECK(std::bit_cast<std::uint32_t>(rows[l].net) == std::bit_cast<std::uint32_t>(fused_rows[l].net));
      CHECK(std::bit_cast<std::uint32_t>(rows[l].absolute) == std::bit_cast<std::uint32_t>(fused_rows[l].absolute));
    }
    ++packets;
  }
  CHECK(lit > samples.size() / 2);
  CHECK(differs_with_bounce == packets);
}

TEST_CASE("Cluster tree: every sample in one leaf, nested ranges, bounds that hold, one subtree per part, a group's parts side by side") {
  std::vector<Sample> samples = cornell_samples(2000);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i].group = (i * 7 / samples.size()) % 3;
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i].moves = i % 2;
  ClusterTree tree;
  tree.build(samples, 3);
  auto check_tree = [&](const ClusterTree& t) {
    std::vector<int> seen(samples.size(), 0);
    for (const ClusterNode& node : t.nodes()) {
      if (node.leaf()) {
        CHECK(node.count >= 1);
        CHECK(node.count <= kLeafSize);
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) ++seen[t.order()[k]];
      } else {
        const ClusterNode& c0 = t.nodes()[node.child[0]];
        const ClusterNode& c1 = t.nodes()[node.child[1]];
        CHECK(c0.first == node.first);
        CHECK(c1.first == c0.first + c0.count);
        CHECK(c0.count + c1.count == node.count);
      }
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const Sample& s = samples[t.order()[k]];
        const float slack = 1e-5f * (1.0f + node.radius);
        CHECK(glm::length(s.position - node.centre) + std::sqrt(s.area / 3.14159265f) <= node.radius + slack);
        CHECK(std::fabs(glm::dot(s.position - node.centre, node.normal)) <= node.thickness + slack);
        for (int axis = 0; axis < 3; ++axis)
          CHECK(std::fabs(s.position[axis] - node.box_centre[axis]) <= node.box_half[axis] + slack);
        if (node.cone_sin < 1.0f) {
          const float c = glm::dot(s.normal, node.normal);
          CHECK(c >= std::sqrt(1.0f - node.cone_sin * node.cone_sin) - 1e-4f);
        }
      }
    }
    CHECK(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
    // Every group has static and moving samples here: two parts each, static first, each the
    // subtree of exactly its samples, a group's two side by side (so the group is one run)
    REQUIRE(t.parts().size() == 6);
    for (std::size_t q = 1; q < 6; ++q) CHECK(t.parts()[q].first == t.parts()[q - 1].first + t.parts()[q - 1].count);
    for (std::size_t q = 0; q < 6; ++q) {
      const ClusterTree::Part& part = t.parts()[q];
      const ClusterNode& root = t.nodes()[part.root];
      CHECK(part.group == q / 2);
      CHECK((root.first == part.first && root.count == part.count));
      std::size_t in_part = 0;
      for (const Sample& s : samples) in_part += s.group == part.group && s.moves == q % 2;
      CHECK(part.count == in_part);
      for (std::uint32_t k = part.first; k < part.first + part.count; ++k) {
        CHECK(samples[t.order()[k]].group == part.group);
        CHECK(samples[t.order()[k]].moves == q % 2);
      }
    }
  };
  check_tree(tree);
  // Refit after the samples move: same topology, bounds valid again
  const std::vector<std::uint32_t> order = tree.order();
  for (Sample& s : samples) s.position += vec3(0.3f, -0.2f, 0.1f) + 0.05f * vec3(s.position.y, 0.0f, 0.0f);
  tree.refit(samples);
  CHECK(tree.order() == order);
  check_tree(tree);
}

TEST_CASE("Cluster tree: a refit of the parts that moved has the bits of a whole refit") {
  std::vector<Sample> samples = cornell_samples(2000);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i].moves = (i * 5 / samples.size()) == 2;
  ClusterTree partial, whole, threaded;
  partial.build(samples, 1);
  whole.build(samples, 1);
  threaded.build(samples, 1);
  REQUIRE(partial.parts().size() == 2);
  REQUIRE(partial.work_subtrees().size() > 8);
  const std::uint8_t changed[2] = {0, 1};  // the moving part
  ThreadPool three(3);
  for (int frame = 1; frame <= 3; ++frame) {
    for (Sample& s : samples)
      if (s.moves) s.position += vec3(0.01f * frame, -0.02f, 0.005f), s.area *= 1.1f;
    partial.refit(samples, changed);
    whole.refit(samples);
    threaded.refit(samples, changed, &three);  // (its work shares on three threads)
    REQUIRE(partial.nodes().size() == whole.nodes().size());
    auto bits = [](const ClusterNode& n) {
      std::vector<std::uint32_t> b;
      for (float x : {n.centre.x, n.centre.y, n.centre.z, n.radius, n.normal.x, n.normal.y, n.normal.z, n.cone_sin,
                      n.box_centre.x, n.box_centre.y, n.box_centre.z, n.box_half.x, n.box_half.y, n.box_half.z,
                      n.thickness, n.a})
        b.push_back(std::bit_cast<std::uint32_t>(x));
      return b;
    };
    std::size_t differ = 0, differ_threaded = 0;
    for (std::size_t i = 0; i < whole.nodes().size(); ++i) {
      differ += bits(partial.nodes()[i]) != bits(whole.nodes()[i]);
      differ_threaded += bits(threaded.nodes()[i]) != bits(whole.nodes()[i]);
    }
    CHECK(differ == 0);
    CHECK(differ_threaded == 0);
  }
  // What it skips: the static part's members, and its nodes but those above the work shares
  // (kept as they were); every node of the moving part once, children first
  const ClusterTree::Part& still = partial.parts()[0];
  const ClusterTree::Part& moved = partial.parts()[1];
  std::vector<int> visits(partial.nodes().size(), 0), order(partial.nodes().size(), -1);
  std::size_t members = 0, visited_still = 0;
  int step = 0;
  partial.for_each_bottom_up(
      changed, nullptr,
      [&](std::size_t k) { members += k >= moved.first && k < moved.first + moved.count; },
      [&](std::size_t i) {
        ++visits[i];
        order[i] = step++;
        visited_still += i >= still.root && i < still.node_end;
      });
  CHECK(members == moved.count);
  for (std::uint32_t i = moved.root; i < moved.node_end; ++i) CHECK(visits[i] == 1);
  CHECK(std::all_of(visits.begin(), visits.end(), [](int v) { return v <= 1; }));
  CHECK(visits[0] == 1);  // the root, above the parts
  CHECK(visited_still <= partial.work_top().size());
  // (a third of the still part's nodes: with leaves of 32 its 1 600 samples have about 160
  // nodes, of which the 48 above the work shares are visited)
  CHECK(visited_still < (still.node_end - still.root) / 3);
  // Children first: a visited node's children are visited before it, or not at all (kept)
  std::size_t late = 0;
  for (std::size_t i = 0; i < partial.nodes().size(); ++i)
    if (order[i] >= 0 && !partial.nodes()[i].leaf())
      for (std::uint32_t c : partial.nodes()[i].child) late += order[c] > order[i];
  CHECK(late == 0);
}

TEST_CASE("Hierarchy: no popping - the approximation error changes smoothly as a light moves") {
  // A floor lit by an emitting patch sliding sideways in small steps; the clusters standing for
  // the light switch levels as it moves. Where the tree switched at a hard threshold, the
  // hierarchy's error against brute force, e = E_tree - E_brute, would jump by about its own size
  // at a switch; blended, it changes little from one step to the next.
  Sample floor_material, light_material;
  floor_material.reflectance = vec3(0.5f);
  light_material.emission = vec3(10.0f);
  std::vector<Sample> base;
  test::add_quad(base, vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), 24, 24, floor_material);
  const std::size_t floor_count = base.size();
  std::vector<Sample> light;
  test::add_quad(light, vec3(0, 0, 0.4f), vec3(0.15f, 0, 0), vec3(0, -0.15f, 0), 8, 8, light_material);
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 1;
  options.hierarchy.emitter_error_scale = 1.0f;  // let the light itself be clustered
  HierarchicalSolver solver;                     // one tree, refit per step: clusters follow the light
  std::vector<double> previous_error;
  double max_error = 0, max_error_step = 0;
  for (int step = 0; step <= 100; ++step) {
    std::vector<Sample> samples = base;
    for (Sample s : light) {
      s.position.x += -0.5f + 0.005f * static_cast<float>(step);
      samples.push_back(s);
    }
    const SolveResult tree = solver.solve(samples, options, pool);
    const SolveResult brute = solve(samples, options, pool);
    std::vector<double> error(floor_count);
    for (std::size_t i = 0; i < floor_count; ++i) {
      error[i] = received_along_normal(tree.irradiance[i]).x - received_along_normal(brute.irradiance[i]).x;
      max_error = std::max(max_error, std::fabs(error[i]));
      if (step > 0) max_error_step = std::max(max_error_step, std::fabs(error[i] - previous_error[i]));
    }
    previous_error = error;
  }
  MESSAGE("largest error " << max_error << ", largest change of the error in one step " << max_error_step);
  CHECK(solver.builds() == 1);
  CHECK(max_error > 0);
  // Measured: 0.065 blended (0.0015 of 0.023), 0.54 with a hard switch of t_distance at the
  // ramp's middle (0.014 of 0.026); with the plain far field, before its second-order term made
  // the error itself smaller, 0.029 and 0.18
  CHECK(max_error_step <= 0.1 * max_error);
}

}  // namespace
}  // namespace pbgi::gi

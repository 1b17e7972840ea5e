// Light leakage and colour shift (slides 26-32) and their fix by group dependencies (33-34), on
// scenes/two_rooms: room A is lit, room B is not, a door between them closes over 0..2 s while
// room B's dependency on room A fades from 1 to 0.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/hierarchical_solver.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "gi_test_util.h"
#include "scenes/gltf_loader.h"

namespace pbgi::gi {
namespace {

const std::string kScenes = PBGI_SOURCE_DIR "/scenes/two_rooms/";
constexpr std::size_t kSamples = 1500;

void ignore(const std::string&) {}

// Area-weighted mean irradiance along the normal of each room's surface samples.
struct RoomLight {
  dvec3 a{0}, b{0};
  bool b_exactly_zero = true;  // every value of every room B sample is 0
  double a_mean() const { return (a.x + a.y + a.z) / 3; }
  double b_mean() const { return (b.x + b.y + b.z) / 3; }
};

// The hierarchical solver (the program's default) unless brute_force.
RoomLight room_light(const std::string& file, float time, bool use_groups, bool brute_force = false) {
  scenes::SceneSelection selection;
  selection.time = time;
  const scenes::Scene scene = scenes::load_gltf_file(kScenes + file, ignore, selection);
  const auto group = [&](const std::string& name) {
    const auto it = std::find(scene.group_names.begin(), scene.group_names.end(), name);
    REQUIRE(it != scene.group_names.end());
    return static_cast<std::uint32_t>(it - scene.group_names.begin());
  };
  const std::uint32_t room_a = group("room_a"), room_b = group("room_b");
  const SampledScene sampled = place_samples(scene, kSamples, scene.lights);
  REQUIRE(sampled.solve_samples.empty());
  SolveOptions options;
  if (use_groups) options.dependencies = group_dependencies(scene);
  ThreadPool pool(2);
  const SolveResult solution =
      brute_force ? solve(sampled.samples, options, pool) : HierarchicalSolver().solve(sampled.samples, options, pool);
  RoomLight out;
  double area_a = 0, area_b = 0;
  for (std::size_t i = 0; i < sampled.light_sample_begin; ++i) {
    const Sample& s = sampled.samples[i];
    const dvec3 r = dvec3(received_along_normal(solution.irradiance[i])) * double(s.area);
    if (s.group == room_a) {
      out.a += r;
      area_a += s.area;
    } else if (s.group == room_b) {
      out.b += r;
      area_b += s.area;
      for (const vec3& v : solution.irradiance[i].ir) out.b_exactly_zero = out.b_exactly_zero && v == vec3(0);
    }
  }
  out.a /= area_a;
  out.b /= area_b;
  return out;
}

TEST_CASE("Two rooms: without groups light leaks into the dark room, with the door closed and dependency 0, none") {
  bool brute_force = false;
  SUBCASE("hierarchical solver") { brute_force = false; }
  SUBCASE("brute-force solver") { brute_force = true; }
  CAPTURE(brute_force);
  const RoomLight leaky = room_light("two_rooms.gltf", 2.0f, false, brute_force);
  const RoomLight fixed = room_light("two_rooms.gltf", 2.0f, true, brute_force);
  MESSAGE("door closed, --no-groups: room B / room A mean irradiance = " << leaky.b_mean() / leaky.a_mean() << " ("
          << leaky.b_mean() << " / " << leaky.a_mean() << ")");
  MESSAGE("door closed, groups: room B / room A = " << fixed.b_mean() / fixed.a_mean());
  CHECK(leaky.b_mean() > 0.01 * leaky.a_mean());
  CHECK(fixed.b_exactly_zero);
  CHECK(fixed.a_mean() > 0);
}

TEST_CASE("Two rooms: as the door closes and the dependency fades, room B darkens monotonically and without a jump") {
  // With the door open (t = 0, weight 1) groups change nothing
  const RoomLight open = room_light("two_rooms.gltf", 0.0f, true);
  const RoomLight open_plain = room_light("two_rooms.gltf", 0.0f, false);
  CHECK(open.b_mean() == open_plain.b_mean());
  // Frames over the 2 s fade. The fade makes room B's light a continuous function of t that
  // falls from M(0) to 0, so its N steps add up to M(0); with a smooth curve no step should be
  // more than a few times the mean step M(0) / N (we allow 3x for the curve's bend). Switching
  // the dependency off at once instead (the popping slide 34 warns about) is one step of the
  // whole light the closed door still leaks, which must exceed that bound for the check to mean
  // anything.
  constexpr int kSteps = 20;
  std::vector<double> m;
  for (int k = 0; k <= kSteps; ++k) m.push_back(room_light("two_rooms.gltf", 2.0f * k / kSteps, true).b_mean());
  const double bound = 3.0 * m.front() / kSteps;
  double largest = 0;
  for (int k = 0; k < kSteps; ++k) {
    CAPTURE(k);
    CHECK(m[k + 1] <= m[k]);
    largest = std::max(largest, m[k] - m[k + 1]);
  }
  const double pop = room_light("two_rooms.gltf", 2.0f, false).b_mean();
  MESSAGE("room B mean irradiance: " << m.front() << " at t = 0, " << m[kSteps / 2] << " at 1 s, " << m.back()
                                     << " at 2 s; largest step " << largest << ", bound " << bound
                                     << ", a pop would be " << pop);
  CHECK(m.back() == 0.0);
  CHECK(largest <= bound);
  CHECK(pop > bound);
}

TEST_CASE("Two rooms: colour shift -- the red room's light leaks with another colour, the dependency removes it") {
  // Room A's far wall and floor are red. The shared wall's room-A face is lit by white light and
  // red bounce light; its negative light (cast into room B) has that mixed colour, while what it
  // should cancel has a different one, so room B's leak is coloured differently from room A.
  const RoomLight exact = room_light("two_rooms_colour.gltf", 2.0f, false, true);
  const RoomLight leaky = room_light("two_rooms_colour.gltf", 2.0f, false);
  const RoomLight fixed = room_light("two_rooms_colour.gltf", 2.0f, true);
  const auto red_to_green = [](const dvec3& c) { return c.x / c.y; };
  const auto report = [&](const char* solver, const RoomLight& light) {
    MESSAGE("door closed, --no-groups, " << std::string(solver) << ": room A " << light.a.x << " " << light.a.y << " "
            << light.a.z << " (red / green " << red_to_green(light.a) << "), room B " << light.b.x << " "
            << light.b.y << " " << light.b.z << " (red / green " << red_to_green(light.b) << ")");
  };
  report("brute force", exact);
  report("hierarchy", leaky);
  // The shift is the method's (brute force): measured 1.973 against 1.831 (+7.8 %); before the
  // row-sum bound of gi/solver.h, which scales down the bounce of the shared wall's receivers,
  // the hierarchy gave 2.60 against 2.07. The hierarchy keeps it, a little weaker: the leak
  // through a thin wall is the near field's difference of its two faces' light, and the
  // hierarchy's error there is a few per cent of it (at the default setting 1.898 against 1.825,
  // +4.0 %, room B's light 7 % under brute force's; the plain far field at error 0.36 gave +6.6 %).
  CHECK(red_to_green(exact.b) > 1.05 * red_to_green(exact.a));
  CHECK(red_to_green(leaky.b) > 1.02 * red_to_green(leaky.a));
  CHECK(fixed.b_exactly_zero);
}

TEST_CASE("Two rooms: the door is marked as moving, and while it turns the rooms' cuts into the static walls are kept") {
  scenes::SceneSelection selection;
  std::vector<Sample> frames[2];
  GroupDependencies dependencies[2];
  for (int f = 0; f < 2; ++f) {
    selection.time = 0.5f + 0.1f * static_cast<float>(f);
    const scenes::Scene scene = scenes::load_gltf_file(kScenes + "two_rooms.gltf", ignore, selection);
    // The door's two sides hang from the animated hinge; nothing else is animated
    std::size_t animated = 0;
    for (const scenes::Primitive& p : scene.primitives) animated += p.animated;
    CHECK(animated == 2);
    frames[f] = place_samples(scene, kSamples, scene.lights).samples;
    dependencies[f] = group_dependencies(scene);
  }
  ThreadPool pool(2);
  SolveOptions options;
  options.fixed_iterations = 2;
  HierarchicalSolver coherent, fresh;
  options.dependencies = dependencies[0];
  coherent.solve(frames[0], options, pool);
  fresh.solve(frames[0], options, pool);
  CHECK(coherent.tree().parts().size() == 4);  // each room's walls, each room's side of the door
  options.dependencies = dependencies[1];
  const SolveResult kept = coherent.solve(frames[1], options, pool);
  fresh.forget_cuts();
  const SolveResult found = fresh.solve(frames[1], options, pool);
  const HierarchicalSolver::CutCounts& counts = coherent.last_cut_counts();
  MESSAGE("packets that kept their cut " << counts.kept << ", found it again in part " << counts.partly_found
          << ", whole " << counts.found);
  CHECK(counts.partly_found > 2 * counts.found);
  CHECK(test::bit_identical(kept.irradiance, found.irradiance));
}

}  // namespace
}  // namespace pbgi::gi

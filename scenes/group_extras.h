// Group dependencies from glTF `extras` (Bunnell 2010, slides 26-34; docs/groups.md).
//
// Conventions:
//  - A node joins a group with extras {"pbgi_group": "NAME"}; nodes without one take their
//    parent's group, roots without one the group "default". Group 0 is always "default"; the
//    other groups are numbered in the order their names first appear in the file's nodes array.
//    A node's meshes and its KHR_lights_punctual light belong to its group.
//  - A glTF scene lists who depends on whom in its extras:
//        {"pbgi_dependencies": {"RECEIVER": {"EMITTER": WEIGHT, ...}, ...}}
//    WEIGHT in [0, 1] scales what samples of RECEIVER gather from samples of EMITTER (their light
//    and their shadow alike). It is a number, or a track {"times": [t0, t1, ...], "values":
//    [w0, w1, ...]} with strictly increasing times in seconds, interpolated linearly and clamped
//    outside [t0, tn]. Pairs not listed have weight 1. Tracks are evaluated at the time the
//    scene is posed at (SceneSelection::time), independently of the glTF animations.
//  - Every problem (an unknown group name, a weight outside [0, 1], a malformed track, a
//    pbgi_group that is not a non-empty string) throws InputError naming the file and where.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace pbgi::scenes {

// One weight of the table, constant (a single key) or animated.
struct DependencyTrack {
  std::uint32_t receiver = 0, emitter = 0;
  std::vector<float> times, values;  // same length >= 1, times strictly increasing

  float at(float time) const;
};

struct GroupAsset {
  std::vector<std::string> names{"default"};
  std::vector<std::uint32_t> node_group;                    // per node, inheritance resolved
  std::vector<std::vector<DependencyTrack>> scene_weights;  // per glTF scene
};

// `parents` per node (-1 for roots), already checked to form a forest.
GroupAsset read_groups(const tinygltf::Model& model, const std::vector<int>& parents, const std::string& file);

// The weight table at `time`: groups x groups floats, row = receiver, column = emitter; empty
// when no weight is given (every weight 1).
std::vector<float> dependency_weights(const std::vector<DependencyTrack>& tracks, std::size_t groups, float time);

}  // namespace pbgi::scenes

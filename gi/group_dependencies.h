// Group dependencies (Bunnell 2010, slides 33-34): samples belong to groups, and each group says
// how much it depends on every group, from 0 (receives nothing from it) to 1 (everything).
//
// Conventions:
//  - Sample::group is an index below `groups`. Group 0 is the default group of every sample a
//    scene does not assign.
//  - weight[receiver_group * groups + emitter_group] scales what a receiver of the first group
//    gathers from an emitter of the second, both its positive light (B+) and its negative light
//    (B-), so a weight of 0 removes the emitter and its shadow together and leaks nothing.
//  - An empty weight table means every weight is 1 (no dependencies: every sample sees every
//    other); the solvers then take exactly the path they take without groups.
//  - Weights are plain numbers in [0, 1]; animating them over time (a door closing) changes the
//    result continuously, which is what avoids popping (slide 34).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/error.h"

namespace pbgi::gi {

struct GroupDependencies {
  std::size_t groups = 1;
  std::vector<float> weight;  // groups * groups entries, or empty for "all 1"

  bool all_ones() const { return weight.empty(); }

  float operator()(std::uint32_t receiver_group, std::uint32_t emitter_group) const {
    if (weight.empty()) return 1.0f;
    PBGI_ASSERT(receiver_group < groups && emitter_group < groups);
    return weight[receiver_group * groups + emitter_group];
  }

  // Every weight 1, `count` groups.
  static GroupDependencies uniform(std::size_t count) {
    GroupDependencies d;
    d.groups = count;
    d.weight.assign(count * count, 1.0f);
    return d;
  }
};

}  // namespace pbgi::gi

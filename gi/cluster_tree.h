// The cluster tree of the hierarchical solver: a binary tree over the samples whose inner nodes
// stand for their members when a receiver is far enough away (gi/hierarchy.h).
//
// Conventions:
//  - Sort order. Samples are sorted by (group, moves, emissive, normal bin, Morton code of the position), with the
//    sample index breaking ties, so the order and the tree are a pure function of the samples.
//    The normal bin is the dominant axis of the normal with its sign (6 bins), so a node never
//    mixes normals more than 90 degrees apart below the bin level and its mean normal decides
//    well which of its sides a receiver sees. The Morton code quantises the position to 10 bits
//    per axis inside the samples' bounding box.
//  - Shape. Top-down over runs of the sorted order: a run that spans several groups splits at
//    the group boundary nearest its middle, one that spans both parts of a group (static and
//    moving) at their boundary, one that spans several (emissive, bin) segments of one part at
//    the segment boundary nearest its middle; a run within one segment is a
//    leaf if it has at most kLeafSize samples, else it splits at the highest Morton bit in which
//    its first and last keys differ (an octree cell boundary, which keeps nodes compact: fixed
//    runs of 8 would let a leaf straddle a jump of the Morton curve), or in the middle if all
//    its keys are equal. An inner node has exactly two children. Nodes are stored parents first (pre-order), so a reverse
//    loop visits children before parents. Every group's samples form one subtree, and within
//    it its static samples and its moving ones (Sample::moves) one subtree each, the group's
//    *parts* (parts()): a receiver weights or skips a whole group (gi/group_dependencies.h)
//    part by part, and its cut into a part that did not change can be kept while another part
//    moves (gi/hierarchical_solver.h).
//  - Topology vs geometry. build() fixes the order and the topology; refit() recomputes every
//    node's geometry from the samples' current positions, normals and areas, keeping the
//    topology. Animated scenes build once and refit every frame: the same clusters stand for the
//    same samples from frame to frame, so the approximation moves with the geometry instead of
//    jumping when a rebuild would regroup samples (no popping).
//  - Node geometry (all from the members' disks): `a` = sum of A/pi, `centre` = the a-weighted
//    mean position (plain mean if every area is 0), `radius` bounds every member disk (its
//    centre distance plus its own radius sqrt(A/pi)), `normal` = the normalised a-weighted sum
//    of member normals, `cone_sin` = sine of the half-angle of a cone around `normal` that holds
//    every member normal (1 when that angle reaches 90 degrees or the normals cancel),
//    `thickness` bounds every member's distance from the plane through `centre` normal to
//    `normal` (0 for coplanar members; parallel walls at different heights are not flat), and
//    box_centre +- box_half is the axis-aligned box of the member positions.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"
#include "core/thread_pool.h"
#include "gi/sample.h"

namespace pbgi::gi {

// The most samples a leaf holds. A packet's cut opens a leaf into its members, which it sums
// exactly, or uses it whole; larger leaves trade node visits and cluster terms (each a weight or
// a far field for 16 lanes) for member terms, which cost about half a cluster's. Measured on the
// default scene at 10 000 samples (bench/README.md, "Hierarchical solver"), per packet and
// against 8: 16 gave 455 visits / 311 clusters / 410 members instead of 567 / 409 / 198 and a
// moving frame 0.91x, 32 gave 366 / 239 / 684 and 0.81x, 48 and 64 were slower again; a static
// frame (the cached sums) the same at 32.
inline constexpr std::uint32_t kLeafSize = 32;
inline constexpr std::uint32_t kNoChild = 0xffffffffu;

struct ClusterNode {
  vec3 centre{0};
  float radius = 0;
  vec3 normal{0, 0, 1};
  float cone_sin = 1;
  vec3 box_centre{0};          // axis-aligned box of the member positions (disk centres)
  vec3 box_half{0};
  float thickness = 0;         // members' largest distance from the plane through centre along normal
  float a = 0;                 // sum of member A / pi
  std::uint32_t first = 0;     // members: order[first .. first + count)
  std::uint32_t count = 0;
  std::uint32_t child[2] = {kNoChild, kNoChild};  // both kNoChild for a leaf
  bool emissive = false;       // some member emits (Sample::emission > 0 in a channel)

  bool leaf() const { return child[0] == kNoChild; }
};

class ClusterTree {
 public:
  ClusterTree() = default;

  // Sorts the samples and builds the topology, then refits. `groups`: one past the highest
  // Sample::group.
  void build(std::span<const Sample> samples, std::size_t groups);
  // Recomputes node geometry from the samples (same count and order as at build()). With
  // `changed_parts` (one per part), only the nodes of the parts p with changed_parts[p] = 1 (and
  // the nodes above the work shares: for_each_bottom_up below): the same bits as a whole refit if
  // every other part's samples are those of the last refit, bit for bit. On the pool's threads
  // if given: the same bits.
  void refit(std::span<const Sample> samples, std::span<const std::uint8_t> changed_parts = {},
             ThreadPool* pool = nullptr);
  // The pass of a refit (or of anything computed like it: a member from its sample, a node from
  // its members or children) over the parts p with changed_parts[p] = 1 (every part when it is
  // empty), on the pool's threads (null or one thread: on the caller's): every work share
  // (work_subtrees()) that holds a sorted position of such a part calls member(k) for its
  // positions, then node(i) for its nodes, children first; then node(i) for every node above the
  // shares (work_top()), children first. So a share that holds a changed part and unchanged ones
  // visits those too, and every node above the shares is visited: the same bits as visiting only
  // the changed parts and the nodes above them, wherever the unchanged parts' inputs are those
  // of the last pass (as refit() requires).
  template <class Member, class Node>
  void for_each_bottom_up(std::span<const std::uint8_t> changed_parts, ThreadPool* pool, Member&& member,
                          Node&& node) const {
    auto holds_changed_part = [&](const Subtree& share) {
      if (changed_parts.empty()) return true;
      for (std::size_t p = 0; p < parts_.size(); ++p)
        if (changed_parts[p] && parts_[p].first < share.first + share.count &&
            share.first < parts_[p].first + parts_[p].count)
          return true;
      return false;
    };
    auto visit_share = [&](std::size_t w, unsigned) {
      const Subtree& share = work_subtrees_[w];
      if (!holds_changed_part(share)) return;
      for (std::size_t k = share.first; k < share.first + share.count; ++k) member(k);
      for (std::size_t i = share.node_end; i-- > share.root;) node(i);
    };
    if (pool && pool->size() > 1) {
      pool->parallel_for(work_subtrees_.size(), visit_share);
    } else {
      for (std::size_t w = 0; w < work_subtrees_.size(); ++w) visit_share(w, 0);
    }
    for (std::size_t k = work_top_.size(); k-- > 0;) node(work_top_[k]);
  }

  std::size_t sample_count() const { return order_.size(); }
  // order()[k] is the index of the k-th sample of the sorted order.
  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<ClusterNode>& nodes() const { return nodes_; }
  // The parts (a group's static or moving samples, by Sample::moves), in the order of their
  // groups, static first: the subtree of each (nodes root .. node_end - 1, pre-order) and the run
  // of sorted positions it holds.
  struct Part {
    std::uint32_t root, group, first, count, node_end;
  };
  const std::vector<Part>& parts() const { return parts_; }
  // Subtrees that share a whole pass over the tree among threads: disjoint, each of at most
  // 1/kWorkShares of the samples (or a leaf), in pre-order, together holding every member and
  // every node but those above them (work_top(), pre-order): nodes root .. node_end - 1,
  // sorted positions first .. first + count - 1.
  static constexpr std::uint32_t kWorkShares = 32;
  struct Subtree {
    std::uint32_t root, node_end, first, count;
  };
  const std::vector<Subtree>& work_subtrees() const { return work_subtrees_; }
  const std::vector<std::uint32_t>& work_top() const { return work_top_; }
  // Bytes held by the tree (order and nodes).
  std::size_t memory_bytes() const;

 private:
  // in_part: the parent's samples all lie in one part
  std::uint32_t build_range(std::uint32_t first, std::uint32_t last, bool in_part);
  void refit_node(std::span<const Sample> samples, std::size_t i);

  std::vector<std::uint32_t> order_;
  std::vector<std::uint64_t> sorted_key_;  // during build(): the sort key of each sorted position
  std::vector<ClusterNode> nodes_;
  std::vector<Part> parts_;
  std::vector<vec3> normal_sum_;            // per node, the a-weighted sum of member normals
  std::vector<Subtree> work_subtrees_;
  std::vector<std::uint32_t> work_top_;
  // One past the last node of node i's subtree (pre-order: the leaf at the end of its right spine)
  std::uint32_t subtree_end(std::uint32_t i) const;
};

}  // namespace pbgi::gi

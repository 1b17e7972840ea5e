// The emitter tables of gi/hierarchy.h: members and nodes in tree order, and the radiance sums.
// The packet traversal that reads them is gi/hierarchy_packet.cpp.
#include "gi/hierarchy.h"

#include "core/error.h"
#include "gi/form_factor.h"
#include "gi/gather_scaling.h"
#include "gi/solver.h"

namespace pbgi::gi {
namespace {

// -0 as +0. The traversal broadcasts table values to all lanes; it used to broadcast them as
// 0 + x, which turns -0 into +0, so the tables store 0 + x and a plain broadcast keeps those bits.
// (The node radiance sums need nothing: sums that start from +0 never give -0.)
float plus_zero(float x) { return x + 0.0f; }

}  // namespace

HierarchicalEmitters::HierarchicalEmitters(const ClusterTree& tree, std::span<const Sample> samples,
                                           const HierarchyOptions& options, const GroupDependencies& dependencies,
                                           int vector_width)
    : tree_(tree),
      samples_(samples),
      error_(options.error),
      build_(pick_build(vector_width)),
      dependencies_(dependencies) {
  PBGI_ASSERT(tree.sample_count() == samples.size());
  PBGI_ASSERT(options.error >= 0.0f && options.emitter_error_scale > 0.0f);
  std::vector<Member>& members = members_[static_cast<int>(Radiance::solve)];
  members.resize(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[tree.order()[k]];
    Member& m = members[k];
    m.px = plus_zero(s.position.x);
    m.py = plus_zero(s.position.y);
    m.pz = plus_zero(s.position.z);
    m.nx = plus_zero(s.normal.x);
    m.ny = plus_zero(s.normal.y);
    m.nz = plus_zero(s.normal.z);
    m.a = plus_zero(s.area / kPiF);
  }

  // The traversal's compact copy of the node geometry (as the tree's refit left it)
  const float emitter_error = options.error * options.emitter_error_scale;
  const float inv_error2 = options.error > 0.0f ? 1.0f / (options.error * options.error) : 0.0f;
  const float inv_emitter_error2 = options.error > 0.0f ? 1.0f / (emitter_error * emitter_error) : 0.0f;
  const std::vector<ClusterNode>& nodes = tree.nodes();
  visit_.resize(nodes.size());
  shape_.resize(nodes.size());
  // Per node, the sum of its members' a^2, bottom-up: a_C's far field uses the members' own
  // disk term a_member = sum a_j^2 / sum a_j (see the file comment)
  // Likewise whether a member emits (from the samples themselves: the tree's `emissive` is
  // "emission > 0", and a refit tree keeps the flags of its build)
  std::vector<float> sum_a2(nodes.size());
  std::vector<std::uint32_t> emits(nodes.size(), 0);
  for (std::size_t i = nodes.size(); i-- > 0;) {
    const ClusterNode& node = nodes[i];
    if (node.leaf()) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        sum_a2[i] += members[k].a * members[k].a;
        const vec3& e = samples[tree.order()[k]].emission;
        emits[i] |= (e.x != 0.0f || e.y != 0.0f || e.z != 0.0f) ? 1u : 0u;
      }
    } else {
      sum_a2[i] = sum_a2[node.child[0]] + sum_a2[node.child[1]];
      emits[i] = emits[node.child[0]] | emits[node.child[1]];
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const ClusterNode& node = nodes[i];
    PBGI_ASSERT(node.leaf() || node.child[0] == i + 1);
    const float member_a = node.a > 0.0f ? sum_a2[i] / node.a : 0.0f;
    const float full2 = node.radius * node.radius * (node.emissive ? inv_emitter_error2 : inv_error2);
    visit_[i] = {plus_zero(node.centre.x), plus_zero(node.centre.y), plus_zero(node.centre.z), plus_zero(full2),
                 node.leaf() ? kNoChild : node.child[1], node.first, node.count, emits[i]};
    shape_[i] = {plus_zero(node.normal.x), plus_zero(node.normal.y), plus_zero(node.normal.z),
                 plus_zero(node.cone_sin), plus_zero(node.box_centre.x), plus_zero(node.box_centre.y),
                 plus_zero(node.box_centre.z), plus_zero(node.thickness), plus_zero(node.box_half.x),
                 plus_zero(node.box_half.y), plus_zero(node.box_half.z), plus_zero(node.radius),
                 plus_zero(member_a), plus_zero(node.emissive ? emitter_error : options.error), {0, 0}};
  }
}

std::vector<HierarchicalEmitters::Member>& HierarchicalEmitters::members_of(Radiance set) {
  std::vector<Member>& members = members_[static_cast<int>(set)];
  if (set != Radiance::solve) members = geometry();  // (a copy, whose radiance the caller sets)
  return members;
}

void HierarchicalEmitters::set_unit_radiance() {
  std::vector<Member>& members = members_of(Radiance::row_sums);
  for (std::size_t k = 0; k < members.size(); ++k) {
    Member& m = members[k];
    const RowSumRadiance unit = row_sum_radiance(samples_[tree_.order()[k]]);
    for (int c = 0; c < 3; ++c) {
      m.front[c] = plus_zero(unit.front[c] * m.a);
      m.back[c] = plus_zero(unit.back[c] * m.a);
    }
  }
  refit_radiance(Radiance::row_sums);
}

void HierarchicalEmitters::set_radiance(std::span<const SampleIrradiance> current) {
  std::vector<Member>& members = members_of(Radiance::solve);
  PBGI_ASSERT(current.size() == members.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    Member& m = members[k];
    const Sample& s = samples_[tree_.order()[k]];
    const vec3 r = received_along_normal(current[tree_.order()[k]]);
    const vec3 bp = s.emission + s.reflectance * r;
    const vec3 bm = -s.shadow * r;
    for (int c = 0; c < 3; ++c) {
      m.front[c] = plus_zero(m.a * bp[c]);
      m.back[c] = plus_zero(m.a * bm[c]);
    }
  }
  refit_radiance(Radiance::solve);
}

void HierarchicalEmitters::set_direct_radiance() {
  // (What set_radiance computes for R = 0: E + rho * 0 = E and -s * 0 = -0 become plus_zero's +0.)
  std::vector<Member>& members = members_of(Radiance::direct);
  for (std::size_t k = 0; k < members.size(); ++k) {
    Member& m = members[k];
    const Sample& s = samples_[tree_.order()[k]];
    const vec3 bp = s.emission + s.reflectance * vec3(0.0f);
    for (int c = 0; c < 3; ++c) {
      m.front[c] = plus_zero(m.a * bp[c]);
      m.back[c] = plus_zero(m.a * (-s.shadow * 0.0f));
    }
  }
  refit_radiance(Radiance::direct);
}

// -F_c and K_c bottom-up: leaves sum their members in order, inner nodes add their two children.
void HierarchicalEmitters::refit_radiance(Radiance set) {
  const std::vector<ClusterNode>& nodes = tree_.nodes();
  const std::vector<Member>& members = members_[static_cast<int>(set)];
  std::vector<NodeRadiance>& sums = node_radiance_[static_cast<int>(set)];
  sums.resize(nodes.size());
  for (std::size_t i = nodes.size(); i-- > 0;) {
    const ClusterNode& node = nodes[i];
    NodeRadiance& r = sums[i];
    if (node.leaf()) {
      for (int c = 0; c < 3; ++c) r.neg_front[c] = r.back[c] = vec3(0.0f);
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const Member& m = members[k];
        const vec3 n(m.nx, m.ny, m.nz);
        for (int c = 0; c < 3; ++c) {
          r.neg_front[c] += -m.front[c] * n;
          r.back[c] += m.back[c] * n;
        }
      }
    } else {
      const NodeRadiance& r0 = sums[node.child[0]];
      const NodeRadiance& r1 = sums[node.child[1]];
      for (int c = 0; c < 3; ++c) {
        r.neg_front[c] = r0.neg_front[c] + r1.neg_front[c];
        r.back[c] = r0.back[c] + r1.back[c];
      }
    }
  }
}

std::size_t HierarchicalEmitters::memory_bytes() const {
  std::size_t bytes = visit_.capacity() * sizeof(NodeVisit) + shape_.capacity() * sizeof(NodeShape);
  for (int set = 0; set < kRadianceSets; ++set)
    bytes += members_[set].capacity() * sizeof(Member) + node_radiance_[set].capacity() * sizeof(NodeRadiance);
  return bytes;
}

}  // namespace pbgi::gi

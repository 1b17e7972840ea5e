// The emitter tables of gi/hierarchy.h: members and nodes in tree order, and the radiance sums.
// The packet traversal that reads them is gi/hierarchy_packet.cpp.
#include "gi/hierarchy.h"

#include "core/error.h"
#include "core/thread_pool.h"
#include "gi/form_factor.h"
#include "gi/gather_scaling.h"
#include "gi/solver.h"

namespace pbgi::gi {
namespace {

// -0 as +0. The traversal broadcasts table values to all lanes as they are stored; the tables
// store 0 + x, which turns -0 into +0, so a plain broadcast gives the bits of broadcasting 0 + x.
// (The node radiance sums need nothing: sums that start from +0 never give -0.)
float plus_zero(float x) { return x + 0.0f; }
vec3 plus_zero(vec3 x) { return x + vec3(0.0f); }

}  // namespace

HierarchicalEmitters::HierarchicalEmitters(const ClusterTree& tree, std::span<const Sample> samples,
                                           const HierarchyOptions& options, const GroupDependencies& dependencies,
                                           int vector_width)
    : tree_(tree), options_(options), vector_width_(vector_width), build_(pick_build(vector_width)) {
  PBGI_ASSERT(options.error >= 0.0f && options.emitter_error_scale > 0.0f);
  update(samples, dependencies);
}

bool HierarchicalEmitters::fits(const HierarchyOptions& options, int vector_width) const {
  return options.error == options_.error && options.emitter_error_scale == options_.emitter_error_scale &&
         vector_width == vector_width_;
}

void HierarchicalEmitters::update(std::span<const Sample> samples, const GroupDependencies& dependencies,
                                  std::span<const std::uint8_t> changed_parts, ThreadPool* pool) {
  PBGI_ASSERT(tree_.sample_count() == samples.size());
  const std::vector<ClusterNode>& nodes = tree_.nodes();
  const bool whole = changed_parts.empty() || visit_.size() != nodes.size();
  if (whole) changed_parts = {};
  samples_ = samples;
  dependencies_ = &dependencies;
  std::vector<Member>& members = members_[static_cast<int>(Radiance::solve)];
  members.resize(samples.size());
  auto member = [&](std::size_t k) {
    const Sample& s = samples[tree_.order()[k]];
    Member& m = members[k];
    m.px = plus_zero(s.position.x);
    m.py = plus_zero(s.position.y);
    m.pz = plus_zero(s.position.z);
    m.nx = plus_zero(s.normal.x);
    m.ny = plus_zero(s.normal.y);
    m.nz = plus_zero(s.normal.z);
    m.a = plus_zero(s.area / kPiF);
  };

  // The traversal's compact copy of the node geometry (as the tree's refit left it), bottom-up:
  // per node also the sum of its members' a^2, since a_C's far field uses the members' own disk
  // term a_member = sum a_j^2 / sum a_j (see the file comment), and whether a member emits (from
  // the samples themselves: the tree's `emissive` is "emission > 0", and a refit tree keeps the
  // flags of its build)
  const float emitter_error = options_.error * options_.emitter_error_scale;
  const float inv_error2 = options_.error > 0.0f ? 1.0f / (options_.error * options_.error) : 0.0f;
  const float inv_emitter_error2 = options_.error > 0.0f ? 1.0f / (emitter_error * emitter_error) : 0.0f;
  visit_.resize(nodes.size());
  shape_.resize(nodes.size());
  sum_a2_.resize(nodes.size());
  tree_.for_each_bottom_up(changed_parts, pool, member, [&](std::size_t i) {
    const ClusterNode& node = nodes[i];
    PBGI_ASSERT(node.leaf() || node.child[0] == i + 1);
    float sum_a2 = 0.0f;
    std::uint32_t emits = 0;
    if (node.leaf()) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        sum_a2 += members[k].a * members[k].a;
        const vec3& e = samples[tree_.order()[k]].emission;
        emits |= (e.x != 0.0f || e.y != 0.0f || e.z != 0.0f) ? 1u : 0u;
      }
    } else {
      sum_a2 = sum_a2_[node.child[0]] + sum_a2_[node.child[1]];
      emits = visit_[node.child[0]].emits | visit_[node.child[1]].emits;
    }
    sum_a2_[i] = sum_a2;
    const float member_a = node.a > 0.0f ? sum_a2 / node.a : 0.0f;
    const float full2 = node.radius * node.radius * (node.emissive ? inv_emitter_error2 : inv_error2);
    const float ramp_scale = 1.0f / (kDistanceRamp * full2);
    visit_[i] = {plus_zero(node.centre.x), plus_zero(node.centre.y), plus_zero(node.centre.z), plus_zero(ramp_scale),
                 node.leaf() ? kNoChild : node.child[1], node.first, node.count, emits};
    shape_[i] = {plus_zero(node.normal.x), plus_zero(node.normal.y), plus_zero(node.normal.z),
                 plus_zero(node.cone_sin), plus_zero(node.box_centre.x), plus_zero(node.box_centre.y),
                 plus_zero(node.box_centre.z), plus_zero(node.thickness), plus_zero(node.box_half.x),
                 plus_zero(node.box_half.y), plus_zero(node.box_half.z), plus_zero(node.radius),
                 plus_zero(member_a), plus_zero(node.emissive ? emitter_error : options_.error), {0, 0}};
  });
  // The row-sum and direct radiance follow with their set_...(), over the parts changed since
  for (Radiance set : {Radiance::row_sums, Radiance::direct}) {
    Stale& stale = stale_[static_cast<int>(set)];
    if (whole) stale.all = true;
    if (stale.all) continue;
    stale.parts.resize(changed_parts.size(), 0);
    for (std::size_t p = 0; p < changed_parts.size(); ++p) stale.parts[p] |= changed_parts[p];
  }
}

std::vector<std::uint8_t> HierarchicalEmitters::take_stale_parts(Radiance set) {
  PBGI_ASSERT(set != Radiance::solve);
  Stale& stale = stale_[static_cast<int>(set)];
  std::vector<std::uint8_t> parts = stale.all ? std::vector<std::uint8_t>{} : stale.parts;
  stale.all = false;
  stale.parts.assign(tree_.parts().size(), 0);
  members_[static_cast<int>(set)].resize(geometry().size());
  node_radiance_[static_cast<int>(set)].resize(tree_.nodes().size());
  if (set != Radiance::row_sums) node_moments_[static_cast<int>(set)].resize(tree_.nodes().size());
  return parts;
}

void HierarchicalEmitters::set_unit_radiance(ThreadPool* pool) {
  const std::vector<std::uint8_t> changed_parts = take_stale_parts(Radiance::row_sums);
  std::vector<Member>& members = members_[static_cast<int>(Radiance::row_sums)];
  auto member = [&](std::size_t k) {
    Member& m = members[k];
    m = geometry()[k];
    const RowSumRadiance unit = row_sum_radiance(samples_[tree_.order()[k]]);
    for (int c = 0; c < 3; ++c) {
      m.front[c] = plus_zero(unit.front[c] * m.a);
      m.back[c] = plus_zero(unit.back[c] * m.a);
    }
  };
  tree_.for_each_bottom_up(changed_parts, pool, member, [&](std::size_t i) { node_radiance(Radiance::row_sums, i); });
}

void HierarchicalEmitters::set_radiance(std::span<const SampleIrradiance> current, ThreadPool* pool) {
  std::vector<Member>& members = members_[static_cast<int>(Radiance::solve)];
  PBGI_ASSERT(current.size() == members.size());
  node_radiance_[static_cast<int>(Radiance::solve)].resize(tree_.nodes().size());
  node_moments_[static_cast<int>(Radiance::solve)].resize(tree_.nodes().size());
  auto member = [&](std::size_t k) {
    Member& m = members[k];
    const Sample& s = samples_[tree_.order()[k]];
    const vec3 r = received_along_normal(current[tree_.order()[k]]);
    const vec3 bp = s.emission + s.reflectance * r;
    const vec3 bm = -s.shadow * r;
    for (int c = 0; c < 3; ++c) {
      m.front[c] = plus_zero(m.a * bp[c]);
      m.back[c] = plus_zero(m.a * bm[c]);
    }
  };
  tree_.for_each_bottom_up({}, pool, member, [&](std::size_t i) { node_radiance(Radiance::solve, i); });
}

void HierarchicalEmitters::set_direct_radiance(ThreadPool* pool) {
  // (What set_radiance computes for R = 0: E + rho * 0 = E and -s * 0 = -0 become plus_zero's +0.)
  const std::vector<std::uint8_t> changed_parts = take_stale_parts(Radiance::direct);
  std::vector<Member>& members = members_[static_cast<int>(Radiance::direct)];
  auto member = [&](std::size_t k) {
    Member& m = members[k];
    m = geometry()[k];
    const Sample& s = samples_[tree_.order()[k]];
    const vec3 bp = s.emission + s.reflectance * vec3(0.0f);
    for (int c = 0; c < 3; ++c) {
      m.front[c] = plus_zero(m.a * bp[c]);
      m.back[c] = plus_zero(m.a * (-s.shadow * 0.0f));
    }
  };
  // A node none of whose members emits sends nothing: every sum and moment +0, the bits that
  // node_radiance would add up to from its members' +0 (its members are kept, so that a gather
  // over all entries reads finite geometry), in a store instead of a pass over them (a moving
  // frame spent a sixth of its work outside the gathers there)
  std::vector<NodeRadiance>& sums = node_radiance_[static_cast<int>(Radiance::direct)];
  std::vector<NodeMoments>& moments = node_moments_[static_cast<int>(Radiance::direct)];
  tree_.for_each_bottom_up(changed_parts, pool, member, [&](std::size_t i) {
    if (visit_[i].emits) {
      node_radiance(Radiance::direct, i);
    } else {
      sums[i] = {{vec3(0.0f), vec3(0.0f), vec3(0.0f)}, {vec3(0.0f), vec3(0.0f), vec3(0.0f)}, vec3(0.0f), 0.0f, 0.0f};
      moments[i] = {vec3(0.0f), 0.0f, 0.0f};
    }
  });
}

// -F_c and K_c bottom-up: leaves sum their members in order, inner nodes add their two children.
void HierarchicalEmitters::node_radiance(Radiance set, std::size_t i) {
  const ClusterNode& node = tree_.nodes()[i];
  const std::vector<Member>& members = members_[static_cast<int>(set)];
  std::vector<NodeRadiance>& sums = node_radiance_[static_cast<int>(set)];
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
  // (The row sums keep the plain far field: gi/hierarchy.h)
  if (set != Radiance::row_sums) node_moments(set, i);
}

void HierarchicalEmitters::node_moments(Radiance set, std::size_t i) {
  const ClusterNode& node = tree_.nodes()[i];
  std::vector<NodeMoments>& all_moments = node_moments_[static_cast<int>(set)];
  NodeMoments& moments = all_moments[i];
  moments = {vec3(0.0f), 0.0f, 0.0f};
  if (node.leaf()) {
    const std::vector<Member>& members = members_[static_cast<int>(set)];
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      const Member& m = members[k];
      const vec3 d = vec3(m.px, m.py, m.pz) - node.centre;
      const float w = (std::abs(m.front[0]) + std::abs(m.front[1])) + std::abs(m.front[2]);
      moments.w += w;
      moments.wd += w * d;
      moments.wdd += w * dot(d, d);
    }
  } else {
    // The children's moments about their centres, moved to this node's: with o the offset of a
    // child's centre, sum w |d + o|^2 = Wdd + 2 o . Wd + W |o|^2 (no cancellation of large
    // terms, as sums of w |p|^2 would have)
    for (const std::uint32_t child : node.child) {
      const NodeMoments& from = all_moments[child];
      const vec3 o = tree_.nodes()[child].centre - node.centre;
      moments.w += from.w;
      moments.wd += from.wd + from.w * o;
      moments.wdd += (from.wdd + 2.0f * dot(o, from.wd)) + from.w * dot(o, o);
    }
  }
  // (No radiance, no moments: the terms they scale are zero then. A curved cluster keeps the
  // plain far field: gi/hierarchy.h)
  NodeRadiance& r = node_radiance_[static_cast<int>(set)][i];
  const bool weighted = moments.w > 0.0f && node.cone_sin <= kSecondOrderConeSin;
  r.mu = weighted ? plus_zero(moments.wd / moments.w) : vec3(0.0f);
  const float sigma = weighted ? std::max(0.0f, moments.wdd) / (2.0f * moments.w) : 0.0f;
  r.sigma4 = plus_zero(4.0f * sigma);
  r.sigma12 = plus_zero(12.0f * sigma);
}

std::size_t HierarchicalEmitters::memory_bytes() const {
  std::size_t bytes = visit_.capacity() * sizeof(NodeVisit) + shape_.capacity() * sizeof(NodeShape);
  for (int set = 0; set < kRadianceSets; ++set)
    bytes += members_[set].capacity() * sizeof(Member) + node_radiance_[set].capacity() * sizeof(NodeRadiance) +
             node_moments_[set].capacity() * sizeof(NodeMoments);
  bytes += sum_a2_.capacity() * sizeof(float);
  return bytes;
}

}  // namespace pbgi::gi

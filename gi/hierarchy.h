// The hierarchical gather: what the brute-force solver sums over every emitter (gi/solver.h),
// summed over a cut of the cluster tree (gi/cluster_tree.h) chosen per receiver.
//
// Far field. A cluster C stands for its members j with, per colour channel c,
//     F_c = sum_j a_j B+_j,c n_j        K_c = sum_j a_j B-_j,c n_j        (a_j = A_j / pi)
// (vectors, recomputed bottom-up every iteration), and with v = centre_C - p_i it sends
//     L_c = -(F_c . v)  when the receiver is in front of C (normal_C . v < 0),  K_c . v  behind,
// into exactly the brute-force sums with f = 1 / (r2 (r2 + a_m)):
//     S0 += f L ci,  St += f L ti,  Sb += f L bi     (ci = n_i . v, ti = t_i . v, bi = b_i . v).
// For members that all lie on one side of the receiver (all n_j . v_ij of one sign) and a
// receiver that sees all of them in its front hemisphere, sum_j a_j B_j |n_j . v_ij| is exactly
// the dot product above with v_ij replaced by v: the only approximations are the common
// position (every v_ij taken as v) and the common distance term. That term keeps the members'
// own disk size, a_m = sum a_j^2 / sum a_j (their a-weighted mean a), not the cluster's total
// a_C: each member is a small disk, and r2 + a_C would dim a cluster by a_C / r2, about
// error^2 (4 % at the default), which would be most of the hierarchy's error (RMS 0.61 % with
// a_C against 0.26 % with a_m on the default scene at error 0.2, bench/hierarchy_bench).
//
// Second order. With d_j = p_j - centre_C, each member's term is the kernel
// g(v) = (S . v) v phi(|v|^2), phi(q) = 1 / (q (q + a_m)), at v + d_j. The plain term above is g(v)
// for the sum S; the next two orders of the expansion are the first moment (the members off the
// centre, weighted by what they send) and the second (their spread, which raises the mean of
// 1/r^4 over the cluster). Each alone makes the error worse (they cancel in part);
// together they halve it. The form kept costs about a third of a cluster term more, because it
// folds into the vector each channel's x multiplies:
//   - the moments are one set per node for all channels and both sides, weighted by the members'
//     w_j = sum_c |a_j B+_j,c| (the sides send in proportion where a cluster's reflectance and
//     shadow are uniform, and a separate set per side measured the same to three digits): mu =
//     sum w_j d_j / W and sigma = sum w_j |d_j|^2 / (2 W), bottom-up by parallel axes;
//   - the spread is taken as isotropic in the cluster's plane, C = sigma (I - n_C n_C^T), and the
//     first moment as S mu^T (the members' S along their common normal), so S . mu and C S vanish;
//   - a_m is neglected beside q in the derivatives of phi (q >= r_full^2 where a cluster is used).
// Then G_c += x_c fm (c1 v + c2 n_C + mu) with iq = 1/q, c = n_C . v:
//   c1 = 1 + iq (4 sigma - 4 mu . v) - 12 sigma (c iq)^2,   c2 = 4 sigma c iq.
// Clusters whose normals spread beyond kSecondOrderConeSin keep the plain term: the planar model
// misjudges them (CesiumMan's worst sample 4.2 % with it at error 0.45, 2.0 % without). The row
// sums (gi/gather_scaling.h) keep the plain term too: with it the bounded receivers' scaling
// comes out worse (max 10-11 % on the short block's top). On the default scene at the
// same setting the RMS error halves (error 0.4: 0.91 % -> 0.47 %; 0.36: 0.75 % -> 0.31 %), which
// is what lets the default be 0.45 (bench/README.md).
//
// Cut. A cluster is used with a weight t = t_distance t_receiver t_emitter in [0, 1], and its
// children (for a leaf: its members, exactly) with 1 - t, recursively. Each factor is a
// smoothstep of a ramp, so t is a continuous function of the geometry and nothing pops when
// samples move across a threshold:
//   - t_distance: 0 for r <= r_full, 1 for r >= 1.14 r_full (a smoothstep of r2 from r_full^2 to
//     (1 + kDistanceRamp) r_full^2), r_full = radius / error (HierarchyOptions::error, about the
//     angle in radians that the cluster's bounding sphere may subtend for it to start standing
//     alone). The narrower the ramp, the fewer clusters are summed together with their children,
//     and the steeper (still continuous) the blend. Against a ramp from r_full to 1.32 r_full
//     (0.75) at error 0.4, this ramp of 0.3 at error 0.36 is a little more accurate (RMS 0.75 %
//     against 0.78 % on the default scene, bench/hierarchy_bench) with 12 % fewer clusters and
//     6 % fewer members, and a moving light's error changes as smoothly from step to step
//     (tests/gi/hierarchy_test.cpp, "no popping": 0.029 of the largest error against 0.027, and
//     0.18 with a hard switch; with the second-order term below, whose error is smaller,
//     0.065 of it against 0.54 with a hard switch). With the second-order term, a ramp of 0.2 or
//     0.15 costs 5-10 % fewer clusters and is less accurate (RMS 0.62 and 0.64 % at error 0.45,
//     against 0.58 %): the same trade as without it;
//   - t_receiver: 0 for |n_i . v| <= radius, 1 for >= 2 radius: the cluster must lie clearly
//     on one side of the receiver's tangent plane (the receiver's cosine is clamped per member);
//   - t_emitter: for a cluster whose normals spread in a cone of half-angle theta, the receiver
//     must be clearly away from the cluster's horizon band: 0 where the cosine between normal_C and v is at most sigma
//     in magnitude, 1 from 2 sigma on, sigma = sin theta (1 + radius / r); 1 for flat clusters (sigma = 0),
//     whose members always agree on the side.
//
// Groups (gi/group_dependencies.h): the tree holds each group's samples in one subtree, and
// within it the group's static and moving samples (Sample::moves) in one subtree each, the
// group's parts (ClusterTree::parts). A receiver enters each part's subtree with weight 1 if it
// depends on the part's group at all and skips it at weight 0; its sums over the part are then
// scaled by the dependency, so that a weight that changes (an animated dependency) leaves the
// cut as it was.
//
// Receivers are processed in packets, one lane each (16 lanes with AVX-512, else 8), in two
// phases. find_cut decides the packet's cut part by part, level by level from each part's root
// (a node is opened when any lane needs its children), and records it (PacketCut): the clusters
// used and the leaves opened, with each lane's weights; gather_cut sums a recorded cut with the
// current radiance. A cut depends on the geometry only, so a solve finds it once and every
// later iteration only sums it, and a part's share of it depends on that part and the receivers
// only, so refind_cut finds again only the parts that changed (gi/hierarchical_solver.h).
// A lane's own weights make its result independent of the other lanes of its packet except for
// added zeros, so it is the same as a single-receiver traversal, in a packet of 8 or of 16. Every
// lane's sums run in a fixed order: part by part (ClusterTree::parts), within a part by depth and
// then by node index (clusters and members in two sums, added at the end of the part), the
// parts' sums added in part order; no thread count or vector width enters the arithmetic.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/uninitialized_allocator.h"
#include "gi/cluster_tree.h"
#include "gi/group_dependencies.h"
#include "gi/sample.h"

namespace pbgi {
class ThreadPool;
}

namespace pbgi::gi {

struct SampleIrradiance;
struct RowSums;

// t_distance's ramp in r2, as a fraction of r_full^2 (above)
inline constexpr float kDistanceRamp = 0.3f;
// The sine of the widest normal cone (ClusterNode::cone_sin) of a cluster that takes the far
// field's second-order term (above)
inline constexpr float kSecondOrderConeSin = 0.5f;

struct HierarchyOptions {
  // The angle, in radians, below which a cluster's bounding sphere (seen from the receiver) lets
  // the cluster stand for its members. Smaller is more accurate and slower; 0 is brute force.
  float error = 0.45f;
  // Clusters of emitters (area lights: Sample::emission > 0) use error * emitter_error_scale:
  // direct light is the brightest and sharpest part of the result.
  float emitter_error_scale = 0.25f;
};

// The most receivers a packet holds: 16 with the AVX-512 build, else 8
// (HierarchicalEmitters::packet_size()).
inline constexpr std::size_t kPacketSize = 16;

// A packet's sums before the basis transform: S0, St, Sb per channel and lane
struct PacketSums {
  float s0[3][kPacketSize], st[3][kPacketSize], sb[3][kPacketSize];
};

// A packet's cut: the clusters it uses and the leaves it opens, each with its lane weights, in
// traversal order. It depends on the geometry only (the receivers, the tree, the options, the
// group dependencies), not on the radiance, so one cut serves every iteration of a solve, and
// the solves of later frames while nothing moves (gi/hierarchical_solver.h).
struct PacketCut {
  // An entry is a node index, with kWeighted set when its lane weights follow in the weights
  // array (`lanes` values each, in entry order); without it the weights are 1 in the
  // receivers' lanes and 0 in empty ones. Stored weights are fixed point, w = q / kWeightOne
  // (rounded to nearest; steps of 3e-5, far below the hierarchy's error, and the cut a solve
  // finds and the cut it keeps are the same bits).
  static constexpr std::uint32_t kWeighted = 0x80000000u;
  static constexpr float kWeightOne = 32768.0f;
  std::uint32_t lanes = 0;  // the packet size it was found for, floats per stored weight
  // (The find makes room for a whole level's entries before it writes them: not zeroed first)
  template <class T>
  using Array = std::vector<T, UninitializedAllocator<T>>;
  Array<std::uint32_t> clusters, leaves;
  Array<std::uint16_t> cluster_weights, leaf_weights;
  // The cut is the cuts of the tree's parts (ClusterTree::parts()) one after another, in each
  // of the four arrays; part_ends[p] is where part p's entries end. So the entries of a part
  // that did not change can be kept while another part is found again (refind_cut).
  struct Ends {
    std::uint32_t clusters, cluster_weights, leaves, leaf_weights;
  };
  std::vector<Ends> part_ends;

  std::size_t memory_bytes() const {
    return (clusters.capacity() + leaves.capacity()) * sizeof(std::uint32_t) +
           (cluster_weights.capacity() + leaf_weights.capacity()) * sizeof(std::uint16_t) +
           part_ends.capacity() * sizeof(Ends);
  }
};

// A packet's row sums (gi/gather_scaling.h) per lane: S0 of the row-sum radiance's channels 0
// (the net form-factor sum) and 1 (the absolute row sum), along the normal only, which is all
// the scaling reads
struct PacketRowSums {
  float s0[2][kPacketSize];
};

// A part's share of a packet's row sums (HierarchicalEmitters::gather_cut_row_sums), before
// the part's dependency weights. Kept per packet and part by the solver, so that a part that
// did not change is not summed again.
struct PartSums {
  float v[2][kPacketSize];  // [channel][lane]
};

// Emitter side of the hierarchical gather for one solve: the tree (built or refit on these
// samples), the samples' geometry in tree order, and the radiance sums of every node.
class HierarchicalEmitters {
 public:
  // vector_width as SolveOptions::vector_width, which picks the build (pick_build below; the
  // results are the same bits).
  HierarchicalEmitters(const ClusterTree& tree, std::span<const Sample> samples, const HierarchyOptions& options,
                       const GroupDependencies& dependencies, int vector_width = 0);
  // Made with these options and vector width
  bool fits(const HierarchyOptions& options, int vector_width) const;
  // The tables again for `samples` after the tree's refit, and the gathers' dependencies: with
  // `changed_parts` (one per part of the tree) only the parts p with changed_parts[p] = 1 (and
  // the nodes above the parts), the same bits as all if every other part's samples are those of
  // the last update, bit for bit (the tree's topology unchanged). The dependencies and samples
  // must outlive the gathers. On the pool's threads if given (the same bits).
  void update(std::span<const Sample> samples, const GroupDependencies& dependencies,
              std::span<const std::uint8_t> changed_parts = {}, ThreadPool* pool = nullptr);

  // The radiance the gathers sum, in three sets that coexist (so that one pass over a packet's
  // cut can measure its row sums, its direct light and its first iteration, gi/hierarchical_solver.h):
  enum class Radiance { solve, row_sums, direct };
  //  - row_sums: gi/gather_scaling.h's row_sum_radiance for every sample, which
  //    gather_cut_row_sums sums:
  //    net form-factor sums and absolute row sums (gi/solver.h). A cluster's absolute sum is its
  //    usual far-field term with these positive radiances: F from its members' fronts, K from
  //    their backs, used apart (in front of the cluster F, behind it K), which is the sum of the
  //    members' |terms| wherever they all show the receiver one side, as the cut requires
  //    (t_emitter);
  void set_unit_radiance(ThreadPool* pool = nullptr);
  //  - solve: B+_j = E_j + rho_j R_j, B-_j = -s_j R_j from `current` (indexed like the samples),
  //    which gather_packet sums, and gather_cut by default (on the pool's threads if given, the
  //    same bits);
  void set_radiance(std::span<const SampleIrradiance> current, ThreadPool* pool = nullptr);
  //  - direct: set_radiance of R = 0 (the same bits): B+ = E, B- = 0, the direct light, which
  //    gather_cut_emitting sums by default.
  // The row-sum and direct sets depend on the samples only: each set_...() recomputes the parts
  // that an update() changed since that set's last setting (every part the first time, or after
  // an update of all), the same bits as recomputing all. Each set_...() runs on the pool's threads
  // if given, the same bits.
  void set_direct_radiance(ThreadPool* pool = nullptr);

  // Receivers per packet: 16 when the AVX-512 build runs, else 8. A receiver's result does not
  // depend on it (nor on which receivers share its packet).
  std::size_t packet_size() const { return build_ == Build::avx512 ? 16 : 8; }
  // Gathers, unscaled, for up to packet_size() receivers: find_cut, then its sums.
  void gather_packet(std::span<const Sample> receivers, SampleIrradiance* out) const;
  // The two phases of a gather: the packet's cut, then its sums with the current radiance (the
  // receivers must be those of the cut).
  void find_cut(std::span<const Sample> receivers, PacketCut& cut) const;
  // find_cut in place for the parts p with changed[p] = 1 (every part if `changed` is empty),
  // keeping the others' entries: `cut` must be these receivers' cut on this tree's topology,
  // found when the kept parts' samples and the receivers' dependencies on them were what they
  // are now. The same bits as find_cut.
  void refind_cut(std::span<const Sample> receivers, std::span<const std::uint8_t> changed, PacketCut& cut) const;
  void gather_cut(std::span<const Sample> receivers, const PacketCut& cut, SampleIrradiance* out,
                  Radiance radiance = Radiance::solve) const;
  // gather_cut over the cut's entries whose members include an emitter (Sample::emission != 0)
  // only: the same bits as over all of them for the direct light, since every other entry then
  // adds exact zeros.
  void gather_cut_emitting(std::span<const Sample> receivers, const PacketCut& cut, SampleIrradiance* out,
                           Radiance radiance = Radiance::direct) const;
  // The row sums (gi/gather_scaling.h): the gather of the row-sum radiance's channels 0 and 1
  // along each receiver's normal, summed as numbers (sum x (n_i . v), not the vector G: the same
  // value as received_along_normal of gather_cut's, to rounding). With `parts` (one per part of
  // the tree), a part p with keep[p] = 1 adds its stored sums instead of its entries' (the same
  // bits if neither its entries nor its samples changed since they were stored), and every
  // other part stores its sums there.
  void gather_cut_row_sums(std::span<const Sample> receivers, const PacketCut& cut, RowSums* out,
                           std::span<PartSums> parts = {}, std::span<const std::uint8_t> keep = {}) const;
  // gather_cut_row_sums (into row_sums, with its `parts` and `keep`) and gather_cut (into out) in
  // one pass over the cut, each entry's geometry computed once: the bits of the two.
  void gather_cut_with_row_sums(std::span<const Sample> receivers, const PacketCut& cut, RowSums* row_sums,
                                SampleIrradiance* out, std::span<PartSums> parts = {},
                                std::span<const std::uint8_t> keep = {}) const;

  // Interactions evaluated by the last gathers, summed over calls (not thread-safe: for
  // benchmarks, with one thread). Counted only when counting is on.
  struct Counters {
    std::size_t cluster_evaluations = 0, member_evaluations = 0, node_visits = 0;
  };
  void set_counting(bool on) { counting_ = on; }
  const Counters& counters() const { return counters_; }

  std::size_t memory_bytes() const;

 private:
  static constexpr int kRadianceSets = 3;  // (Radiance)
  // Node i's radiance sums in set `set` from its members' (a leaf) or its children's, and but for
  // the row sums its moments (node_moments)
  void node_radiance(Radiance set, std::size_t i);
  // Node i's NodeMoments in set `set` from its members' or its children's, and from them its
  // NodeRadiance's mu and sigmas
  void node_moments(Radiance set, std::size_t i);
  // The parts that set `set` must recompute (empty: all), its tables sized; then none are stale.
  // (Its members' radiance is set on a copy of their geometry: geometry())
  std::vector<std::uint8_t> take_stale_parts(Radiance set);
  // The traversal's build (gi/hierarchy_packet.cpp), by SolveOptions::vector_width and the CPU:
  // 0 the best the CPU has, 16 AVX-512 (16 lanes), 8 AVX2 and FMA, 4 or 1 the generic one (both 8 lanes);
  // one the CPU lacks falls back to the next below.
  enum class Build { generic, avx2, avx512 };
  static Build pick_build(int vector_width);
  static void to_basis(const PacketSums& sums, std::size_t lanes, SampleIrradiance* out);
  // Appends part p's cut for these receivers to `cut`
  void find_part_cut(std::span<const Sample> receivers, std::size_t p, PacketCut& cut, std::size_t* counters) const;
  // (With row_sums, also the row sums in the same pass: gather_cut_with_row_sums; kChannels 0,
  // the row sums alone, `set` theirs and `out` unused)
  template <bool kEmittingOnly, int kChannels>
  void evaluate_cut(Radiance set, std::span<const Sample> receivers, const PacketCut& cut, SampleIrradiance* out,
                    PartSums* part_sums = nullptr, const std::uint8_t* keep = nullptr,
                    RowSums* row_sums = nullptr) const;

  const ClusterTree& tree_;
  HierarchyOptions options_;
  int vector_width_;
  Build build_;
  std::span<const Sample> samples_;
  const GroupDependencies* dependencies_ = nullptr;
  // Members in tree order: position, normal, a = A / pi, a B+ and a B- per channel; one table
  // per radiance set (the geometry in each, so that a gather reads one record per member)
  struct Member {
    float px, py, pz, nx, ny, nz, a;
    float front[3], back[3];
  };
  std::vector<Member> members_[kRadianceSets];
  // The members' geometry (the solve set's table, filled by the constructor)
  const std::vector<Member>& geometry() const { return members_[static_cast<int>(Radiance::solve)]; }
  // Per radiance set that depends on the samples only (row_sums, direct): every part stale, or
  // the parts whose samples an update() changed since the set was last set
  struct Stale {
    bool all = true;
    std::vector<std::uint8_t> parts;
  };
  Stale stale_[kRadianceSets];
  // Per node, what the traversal reads, compact (the tree's ClusterNode has 88 bytes with
  // build-only fields): the half line every visit reads (centre, distance ramp, links) and the line
  // that only the cluster's weight and sums read.
  struct alignas(32) NodeVisit {
    // ramp_scale = 1 / (kDistanceRamp r_full^2), r_full = radius / error: t_distance is the
    // smoothstep of r2 ramp_scale - 1 / kDistanceRamp clamped to [0, 1] (one fused multiply-add,
    // no division); infinite where r_full = 0 (in use at any distance)
    float cx, cy, cz, ramp_scale;
    std::uint32_t second_child;    // kNoChild for a leaf; the first child is the next node (pre-order)
    std::uint32_t first, count;       // a leaf's members
    std::uint32_t emits;              // 1 if a member's emission is not 0 (gather_cut_emitting)
  };
  struct alignas(64) NodeShape {
    float nx, ny, nz, cone_sin;
    float bx, by, bz, thickness;   // box centre
    float hx, hy, hz, radius;      // box half extent
    float a, error, pad[2];        // a: a_m (see above); error: HierarchyOptions::error, times emitter_error_scale for emitters
  };
  std::vector<NodeVisit> visit_;
  std::vector<NodeShape> shape_;
  std::vector<float> sum_a2_;  // per node, the sum of its members' a^2
  // Per node: -F_c and K_c (see above), 3 channels each, and the second-order term's moments
  // (see above): mu, the members' radiance-weighted mean offset from the node's centre, and
  // sigma, half their radiance-weighted mean squared distance from it (not set in the row sums'
  // set, which keeps the plain term)
  struct NodeRadiance {
    vec3 neg_front[3], back[3];
    vec3 mu;
    float sigma4, sigma12;  // 4 sigma, 12 sigma
  };
  std::vector<NodeRadiance> node_radiance_[kRadianceSets];
  // Per node, the sums mu and sigma come from, about the node's centre: W = sum w_j, Wd = sum
  // w_j d_j, Wdd = sum w_j |d_j|^2 (d_j = p_j - centre, w_j = sum_c |a_j B+_j,c|), bottom-up by
  // parallel axes
  struct NodeMoments {
    vec3 wd;
    float w, wdd;
  };
  std::vector<NodeMoments> node_moments_[kRadianceSets];
  bool counting_ = false;
  mutable Counters counters_;
};

}  // namespace pbgi::gi

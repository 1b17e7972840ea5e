#include "scenes/subdivision/limit_tessellation.h"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/bfr/tessellation.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "core/error.h"

namespace pbgi::scenes::subdivision {
namespace {

namespace Bfr = OpenSubdiv::Bfr;
namespace Far = OpenSubdiv::Far;

// Faces per parallel task: enough work to amortise a task, few enough to balance two threads.
constexpr std::size_t kFacesPerTask = 16;

// The tessellated vertex first evaluated on each cage vertex and at each interior point of each
// cage edge; later faces copy its position (and stencil).
struct SharedBoundary {
  std::vector<std::optional<std::uint32_t>> on_vertex;                // per cage vertex
  std::vector<std::vector<std::optional<std::uint32_t>>> on_edge;     // per cage edge: interior points from its first end
};

void append_row(scenes::SparseRows& rows, const std::vector<int>& columns, const std::vector<double>& weights) {
  for (int c : columns) rows.columns.push_back(static_cast<std::uint32_t>(c));
  rows.weights.insert(rows.weights.end(), weights.begin(), weights.end());
  rows.offsets.push_back(static_cast<std::uint32_t>(rows.columns.size()));
}

vec3 unit_or(const dvec3& v, const vec3& fallback) {
  const double length = glm::length(v);
  return length > 0.0 && std::isfinite(length) ? vec3(v / length) : fallback;
}

// Newell's normal of a cage face: stands in where the limit derivatives vanish.
vec3 cage_face_normal(const Cage& cage, Far::ConstIndexArray verts) {
  dvec3 n(0.0);
  for (int i = 0; i < verts.size(); ++i) {
    const dvec3& a = cage.positions[verts[i]];
    const dvec3& b = cage.positions[verts[(i + 1) % verts.size()]];
    n += glm::cross(a, b);
  }
  return unit_or(n, vec3(0, 0, 1));
}

// Any unit vector perpendicular to n.
vec3 perpendicular(const vec3& n) {
  const vec3 axis = std::fabs(n.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0);
  return glm::normalize(glm::cross(axis, n));
}

// One face's part of the mesh, evaluated on its own (by any thread): every point's position,
// frame and stencil, its triangles in local indices, and the shared-boundary slot of each
// boundary point. The merge decides, in face order, which of those points are copies.
struct FaceBlock {
  bool has_surface = false;
  std::vector<dvec3> positions;
  std::vector<vec3> normals;
  std::vector<vec4> tangents;
  scenes::SparseRows stencils;
  std::vector<int> facets;
  std::vector<std::optional<std::uint32_t>*> slots;  // per point: its SharedBoundary entry, or null
};

// Per thread: a factory (its cache holds only topology, so what it returns does not depend on
// which faces it saw before), a surface and scratch space.
struct FaceEvaluator {
  explicit FaceEvaluator(const Far::TopologyRefiner& refiner) : factory(refiner, Bfr::SurfaceFactory::Options()) {}
  Bfr::RefinerSurfaceFactory<> factory;
  Bfr::Surface<double> limit;
  std::vector<double> patch_points, coords, stencil;
  std::vector<int> face_rates, control;
};

void evaluate_face(const SubdivisionSurface& surface, const EdgeRates& rates, SharedBoundary& shared, int f,
                   FaceEvaluator& ev, FaceBlock& block) {
  const Cage& cage = surface.cage();
  const Far::TopologyLevel& base = surface.refiner().GetLevel(0);
  const Bfr::Surface<double>::PointDescriptor xyz(3);
  // A face without a limit surface (a hole) leaves a hole.
  block.has_surface = ev.factory.InitVertexSurface<double>(f, &ev.limit);
  if (!block.has_surface) return;
  const Far::ConstIndexArray verts = base.GetFaceVertices(f);
  const Far::ConstIndexArray edges = base.GetFaceEdges(f);
  const int n = verts.size();

  // The tessellation pattern from the edges' rates (edge i runs from face vertex i to i + 1).
  ev.face_rates.assign(n, 1);
  for (int i = 0; i < n; ++i) ev.face_rates[i] = rates[edges[i]];
  Bfr::Tessellation pattern(ev.limit.GetParameterization(), n, ev.face_rates.data(),
                            Bfr::Tessellation::Options().SetFacetSize(3));
  PBGI_ASSERT(pattern.IsValid());
  ev.coords.resize(2 * pattern.GetNumCoords());
  pattern.GetCoords(ev.coords.data());
  block.facets.resize(3 * pattern.GetNumFacets());
  pattern.GetFacets(block.facets.data());

  // Boundary points come first, in order: corner i, then edge i's interior points, for each i.
  block.slots.assign(pattern.GetNumCoords(), nullptr);
  int b = 0;
  for (int i = 0; i < n; ++i) {
    block.slots[b++] = &shared.on_vertex[verts[i]];
    const int e = edges[i];
    const bool along = base.GetEdgeVertices(e)[0] == verts[i];
    for (int k = 1; k < ev.face_rates[i]; ++k) block.slots[b++] = &shared.on_edge[e][(along ? k : ev.face_rates[i] - k) - 1];
  }
  PBGI_ASSERT(b == pattern.GetNumBoundaryCoords());

  // Evaluate the limit surface, its frame and its stencil at every point.
  ev.patch_points.resize(3 * ev.limit.GetNumPatchPoints());
  ev.limit.PreparePatchPoints(&cage.positions[0].x, xyz, ev.patch_points.data(), xyz);
  ev.control.resize(ev.limit.GetNumControlPoints());
  ev.limit.GetControlPointIndices(ev.control.data());
  ev.stencil.resize(ev.control.size());
  const vec3 fallback_normal = cage_face_normal(cage, verts);
  for (int c = 0; c < pattern.GetNumCoords(); ++c) {
    dvec3 p, du, dv;
    ev.limit.Evaluate(&ev.coords[2 * c], ev.patch_points.data(), xyz, &p.x, &du.x, &dv.x);
    const vec3 normal = unit_or(glm::cross(du, dv), fallback_normal);
    block.positions.push_back(p);
    block.normals.push_back(normal);
    block.tangents.push_back(vec4(unit_or(du, perpendicular(normal)), 1.0f));
    ev.limit.EvaluateStencil(&ev.coords[2 * c], ev.stencil.data());
    append_row(block.stencils, ev.control, ev.stencil);
  }
}

// Row `row` of `from` appended to `to`; `from` may be `to` (element by element, no iterators kept).
void append_stencil_row(scenes::SparseRows& to, const scenes::SparseRows& from, std::uint32_t row) {
  const std::uint32_t begin = from.offsets[row], end = from.offsets[row + 1];
  for (std::uint32_t i = begin; i < end; ++i) {
    to.columns.push_back(from.columns[i]);
    to.weights.push_back(from.weights[i]);
  }
  to.offsets.push_back(static_cast<std::uint32_t>(to.columns.size()));
}

// Appends face f's block to the mesh: a boundary point an earlier face already placed takes
// that face's position and stencil (watertight), every other point its own.
void merge_face(const FaceBlock& block, int f, TessellatedMesh& mesh) {
  const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
  for (std::size_t c = 0; c < block.positions.size(); ++c) {
    const std::uint32_t id = first + static_cast<std::uint32_t>(c);
    std::optional<std::uint32_t>* slot = c < block.slots.size() ? block.slots[c] : nullptr;
    if (slot && *slot) {
      const std::uint32_t from = **slot;
      mesh.positions.push_back(mesh.positions[from]);
      append_stencil_row(mesh.stencils, mesh.stencils, from);
    } else {
      if (slot) *slot = id;
      mesh.positions.push_back(block.positions[c]);
      append_stencil_row(mesh.stencils, block.stencils, static_cast<std::uint32_t>(c));
    }
  }
  mesh.normals.insert(mesh.normals.end(), block.normals.begin(), block.normals.end());
  mesh.tangents.insert(mesh.tangents.end(), block.tangents.begin(), block.tangents.end());
  for (std::size_t t = 0; t < block.facets.size() / 3; ++t) {
    for (int j = 0; j < 3; ++j) mesh.indices.push_back(first + static_cast<std::uint32_t>(block.facets[3 * t + j]));
    mesh.triangle_faces.push_back(f);
  }
}

}  // namespace

TessellationSize tessellation_size(const SubdivisionSurface& surface, const EdgeRates& rates) {
  const Far::TopologyLevel& base = surface.refiner().GetLevel(0);
  PBGI_ASSERT(static_cast<int>(rates.size()) == base.GetNumEdges());
  const OpenSubdiv::Sdc::SchemeType scheme = surface.refiner().GetSchemeType();
  TessellationSize size;
  std::vector<int> face_rates;
  for (int f = 0; f < base.GetNumFaces(); ++f) {
    const Far::ConstIndexArray edges = base.GetFaceEdges(f);
    face_rates.resize(edges.size());
    for (int i = 0; i < edges.size(); ++i) face_rates[i] = rates[edges[i]];
    const Bfr::Tessellation pattern(Bfr::Parameterization(scheme, edges.size()), edges.size(), face_rates.data(),
                                    Bfr::Tessellation::Options().SetFacetSize(3));
    size.vertices += static_cast<std::uint64_t>(pattern.GetNumCoords());
    size.triangles += static_cast<std::uint64_t>(pattern.GetNumFacets());
  }
  return size;
}

TessellatedMesh tessellate_limit(const SubdivisionSurface& surface, const EdgeRates& rates, ThreadPool* pool) {
  const Far::TopologyLevel& base = surface.refiner().GetLevel(0);
  PBGI_ASSERT(static_cast<int>(rates.size()) == base.GetNumEdges());
  SharedBoundary shared;
  shared.on_vertex.resize(base.GetNumVertices());
  shared.on_edge.resize(base.GetNumEdges());
  for (int e = 0; e < base.GetNumEdges(); ++e) shared.on_edge[e].resize(rates[e] - 1);

  // Evaluate the faces in blocks of consecutive faces, each block by one thread.
  const std::size_t faces = static_cast<std::size_t>(base.GetNumFaces());
  std::vector<FaceBlock> blocks(faces);
  const unsigned threads = pool ? pool->size() : 1;
  std::vector<std::unique_ptr<FaceEvaluator>> evaluators(threads);
  auto run = [&](std::size_t task, unsigned worker) {
    if (!evaluators[worker]) evaluators[worker] = std::make_unique<FaceEvaluator>(surface.refiner());
    const std::size_t end = std::min(faces, (task + 1) * kFacesPerTask);
    for (std::size_t f = task * kFacesPerTask; f < end; ++f)
      evaluate_face(surface, rates, shared, static_cast<int>(f), *evaluators[worker], blocks[f]);
  };
  const std::size_t tasks = (faces + kFacesPerTask - 1) / kFacesPerTask;
  if (pool) pool->parallel_for(tasks, run);
  else for (std::size_t t = 0; t < tasks; ++t) run(t, 0);

  // Merge them in face order.
  TessellatedMesh mesh;
  for (std::size_t f = 0; f < faces; ++f)
    if (blocks[f].has_surface) merge_face(blocks[f], static_cast<int>(f), mesh);
  return mesh;
}

}  // namespace pbgi::scenes::subdivision

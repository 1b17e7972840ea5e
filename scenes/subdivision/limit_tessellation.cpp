#include "scenes/subdivision/limit_tessellation.h"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/bfr/tessellation.h>

#include <cmath>
#include <optional>

#include "core/error.h"

namespace pbgi::scenes::subdivision {
namespace {

namespace Bfr = OpenSubdiv::Bfr;
namespace Far = OpenSubdiv::Far;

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

}  // namespace

TessellatedMesh tessellate_limit(const SubdivisionSurface& surface, const EdgeRates& rates) {
  const Cage& cage = surface.cage();
  const Far::TopologyLevel& base = surface.refiner().GetLevel(0);
  PBGI_ASSERT(static_cast<int>(rates.size()) == base.GetNumEdges());

  Bfr::RefinerSurfaceFactory<> factory(surface.refiner(), Bfr::SurfaceFactory::Options());
  SharedBoundary shared;
  shared.on_vertex.resize(base.GetNumVertices());
  shared.on_edge.resize(base.GetNumEdges());
  for (int e = 0; e < base.GetNumEdges(); ++e) shared.on_edge[e].resize(rates[e] - 1);

  TessellatedMesh mesh;
  Bfr::Surface<double> limit;
  const Bfr::Surface<double>::PointDescriptor xyz(3);
  std::vector<double> patch_points, coords;
  std::vector<int> facets, face_rates;
  std::vector<std::optional<std::uint32_t>*> slots;
  std::vector<int> control, shared_columns;
  std::vector<double> stencil, shared_weights;
  for (int f = 0; f < base.GetNumFaces(); ++f) {
    // A face without a limit surface (a hole) leaves a hole.
    if (!factory.InitVertexSurface<double>(f, &limit)) continue;
    const Far::ConstIndexArray verts = base.GetFaceVertices(f);
    const Far::ConstIndexArray edges = base.GetFaceEdges(f);
    const int n = verts.size();

    // The tessellation pattern from the edges' rates (edge i runs from face vertex i to i + 1).
    face_rates.assign(n, 1);
    for (int i = 0; i < n; ++i) face_rates[i] = rates[edges[i]];
    Bfr::Tessellation pattern(limit.GetParameterization(), n, face_rates.data(),
                              Bfr::Tessellation::Options().SetFacetSize(3));
    PBGI_ASSERT(pattern.IsValid());
    coords.resize(2 * pattern.GetNumCoords());
    pattern.GetCoords(coords.data());
    facets.resize(3 * pattern.GetNumFacets());
    pattern.GetFacets(facets.data());

    // Which boundary points an earlier face already evaluated. Boundary points come first, in
    // order: corner i, then edge i's interior points, for each i.
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
    slots.assign(pattern.GetNumCoords(), nullptr);
    int b = 0;
    for (int i = 0; i < n; ++i) {
      slots[b++] = &shared.on_vertex[verts[i]];
      const int e = edges[i];
      const bool along = base.GetEdgeVertices(e)[0] == verts[i];
      for (int k = 1; k < face_rates[i]; ++k) slots[b++] = &shared.on_edge[e][(along ? k : face_rates[i] - k) - 1];
    }
    PBGI_ASSERT(b == pattern.GetNumBoundaryCoords());

    // Evaluate the limit surface at every point; a shared point keeps its first position and stencil.
    patch_points.resize(3 * limit.GetNumPatchPoints());
    limit.PreparePatchPoints(&cage.positions[0].x, xyz, patch_points.data(), xyz);
    control.resize(limit.GetNumControlPoints());
    limit.GetControlPointIndices(control.data());
    stencil.resize(control.size());
    const vec3 fallback_normal = cage_face_normal(cage, verts);
    for (int c = 0; c < pattern.GetNumCoords(); ++c) {
      dvec3 p, du, dv;
      limit.Evaluate(&coords[2 * c], patch_points.data(), xyz, &p.x, &du.x, &dv.x);
      const vec3 normal = unit_or(glm::cross(du, dv), fallback_normal);
      const vec3 tangent = unit_or(du, perpendicular(normal));
      const std::uint32_t id = first + static_cast<std::uint32_t>(c);
      std::optional<std::uint32_t>* slot = slots[c];
      if (slot && *slot) {
        const std::uint32_t from = **slot;
        mesh.positions.push_back(mesh.positions[from]);
        const scenes::SparseRows& rows = mesh.stencils;
        shared_columns.assign(rows.columns.begin() + rows.offsets[from], rows.columns.begin() + rows.offsets[from + 1]);
        shared_weights.assign(rows.weights.begin() + rows.offsets[from], rows.weights.begin() + rows.offsets[from + 1]);
        append_row(mesh.stencils, shared_columns, shared_weights);
      } else {
        if (slot) *slot = id;
        mesh.positions.push_back(p);
        limit.EvaluateStencil(&coords[2 * c], stencil.data());
        append_row(mesh.stencils, control, stencil);
      }
      mesh.normals.push_back(normal);
      mesh.tangents.push_back(vec4(tangent, 1.0f));
    }

    for (int t = 0; t < pattern.GetNumFacets(); ++t) {
      for (int j = 0; j < 3; ++j) mesh.indices.push_back(first + static_cast<std::uint32_t>(facets[3 * t + j]));
      mesh.triangle_faces.push_back(f);
    }
  }
  return mesh;
}

}  // namespace pbgi::scenes::subdivision

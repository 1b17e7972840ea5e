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

// The limit points on cage vertices and cage edges, filled by the first face that evaluates them.
struct SharedBoundary {
  std::vector<std::optional<dvec3>> on_vertex;        // per cage vertex
  std::vector<std::vector<std::optional<dvec3>>> on_edge;  // per cage edge: interior points from its first end

  // The position to use for a point first evaluated at `p`.
  dvec3 share(std::optional<dvec3>& slot, const dvec3& p) {
    if (!slot) slot = p;
    return *slot;
  }
};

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

    // Evaluate the limit surface at every point.
    patch_points.resize(3 * limit.GetNumPatchPoints());
    limit.PreparePatchPoints(&cage.positions[0].x, xyz, patch_points.data(), xyz);
    const vec3 fallback_normal = cage_face_normal(cage, verts);
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size());
    for (int c = 0; c < pattern.GetNumCoords(); ++c) {
      dvec3 p, du, dv;
      limit.Evaluate(&coords[2 * c], patch_points.data(), xyz, &p.x, &du.x, &dv.x);
      const vec3 normal = unit_or(glm::cross(du, dv), fallback_normal);
      const vec3 tangent = unit_or(du, perpendicular(normal));
      mesh.positions.push_back(p);
      mesh.normals.push_back(normal);
      mesh.tangents.push_back(vec4(tangent, 1.0f));
    }

    // Boundary points come first, in order: corner i, then edge i's interior points, for each i.
    int b = 0;
    for (int i = 0; i < n; ++i) {
      dvec3& corner = mesh.positions[first + b++];
      corner = shared.share(shared.on_vertex[verts[i]], corner);
      const int e = edges[i];
      const bool along = base.GetEdgeVertices(e)[0] == verts[i];
      for (int k = 1; k < face_rates[i]; ++k) {
        dvec3& point = mesh.positions[first + b++];
        point = shared.share(shared.on_edge[e][(along ? k : face_rates[i] - k) - 1], point);
      }
    }
    PBGI_ASSERT(b == pattern.GetNumBoundaryCoords());

    for (int t = 0; t < pattern.GetNumFacets(); ++t) {
      for (int j = 0; j < 3; ++j) mesh.indices.push_back(first + static_cast<std::uint32_t>(facets[3 * t + j]));
      mesh.triangle_faces.push_back(f);
    }
  }
  return mesh;
}

}  // namespace pbgi::scenes::subdivision

#include "scenes/subdivision/cage_gi_builder.h"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/bfr/tessellation.h>

#include <cmath>

#include "core/error.h"

namespace pbgi::scenes::subdivision {
namespace {

namespace Bfr = OpenSubdiv::Bfr;
namespace Far = OpenSubdiv::Far;

constexpr int kAreaRate = 4;  // segments per edge of the tessellation that measures a face's area

// The limit area of one face: its kAreaRate tessellation's triangles, summed in facet order.
double limit_face_area(const Bfr::Surface<double>& limit, const std::vector<double>& patch_points) {
  const Bfr::Surface<double>::PointDescriptor xyz(3);
  const Bfr::Parameterization param = limit.GetParameterization();
  Bfr::Tessellation pattern(param, kAreaRate, Bfr::Tessellation::Options().SetFacetSize(3));
  std::vector<double> coords(2 * pattern.GetNumCoords());
  pattern.GetCoords(coords.data());
  std::vector<int> facets(3 * pattern.GetNumFacets());
  pattern.GetFacets(facets.data());
  std::vector<dvec3> points(pattern.GetNumCoords());
  for (int c = 0; c < pattern.GetNumCoords(); ++c) limit.Evaluate(&coords[2 * c], patch_points.data(), xyz, &points[c].x);
  double area = 0.0;
  for (int t = 0; t < pattern.GetNumFacets(); ++t) {
    const dvec3& a = points[facets[3 * t]];
    area += 0.5 * glm::length(glm::cross(points[facets[3 * t + 1]] - a, points[facets[3 * t + 2]] - a));
  }
  return area;
}

}  // namespace

std::vector<CageGi::Sample> cage_face_samples(const SubdivisionSurface& surface) {
  const Cage& cage = surface.cage();
  const Far::TopologyLevel& base = surface.refiner().GetLevel(0);
  Bfr::RefinerSurfaceFactory<> factory(surface.refiner(), Bfr::SurfaceFactory::Options());
  const Bfr::Surface<double>::PointDescriptor xyz(3);
  Bfr::Surface<double> limit;
  std::vector<double> patch_points;
  std::vector<CageGi::Sample> samples;
  for (int f = 0; f < base.GetNumFaces(); ++f) {
    if (!factory.InitVertexSurface<double>(f, &limit)) continue;  // a hole
    patch_points.resize(3 * limit.GetNumPatchPoints());
    limit.PreparePatchPoints(&cage.positions[0].x, xyz, patch_points.data(), xyz);
    // The limit point and frame at the face's centre.
    double uv[2];
    limit.GetParameterization().GetCenterCoord(uv);
    dvec3 p, du, dv;
    limit.Evaluate(uv, patch_points.data(), xyz, &p.x, &du.x, &dv.x);
    CageGi::Sample s;
    s.position = vec3(p);
    const dvec3 n = glm::cross(du, dv);
    const double n_length = glm::length(n), du_length = glm::length(du);
    if (n_length > 0.0 && du_length > 0.0 && std::isfinite(n_length)) {
      s.normal = vec3(n / n_length);
      s.tangent = vec4(vec3(du / du_length), 1.0f);
    }
    s.area = static_cast<float>(limit_face_area(limit, patch_points));
    s.face = f;
    samples.push_back(s);
  }
  return samples;
}

CageGi build_cage_gi(const SubdivisionSurface& surface, const TessellatedMesh& mesh) {
  const Far::TopologyLevel& base = surface.refiner().GetLevel(0);
  CageGi gi;
  gi.samples = cage_face_samples(surface);
  // Cage vertex <- the samples of its faces, weighted by area.
  std::vector<int> sample_of_face(base.GetNumFaces(), -1);
  for (std::size_t i = 0; i < gi.samples.size(); ++i) sample_of_face[gi.samples[i].face] = static_cast<int>(i);
  SparseRows& rows = gi.to_cage_vertices;
  for (int v = 0; v < base.GetNumVertices(); ++v) {
    const Far::ConstIndexArray faces = base.GetVertexFaces(v);
    double total = 0.0;
    for (int k = 0; k < faces.size(); ++k)
      if (sample_of_face[faces[k]] >= 0) total += gi.samples[sample_of_face[faces[k]]].area;
    for (int k = 0; k < faces.size() && total > 0.0; ++k) {
      const int s = sample_of_face[faces[k]];
      if (s < 0) continue;
      rows.columns.push_back(static_cast<std::uint32_t>(s));
      rows.weights.push_back(gi.samples[s].area / total);
    }
    rows.offsets.push_back(static_cast<std::uint32_t>(rows.columns.size()));
  }
  // Tessellated vertex <- cage vertices, by the limit stencil that placed it.
  gi.to_render_vertices = mesh.stencils;
  return gi;
}

}  // namespace pbgi::scenes::subdivision

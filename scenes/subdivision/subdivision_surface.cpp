#include "scenes/subdivision/subdivision_surface.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include "core/error.h"
#include "scenes/subdivision/cage_validation.h"

namespace pbgi::scenes::subdivision {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

Sdc::SchemeType sdc_scheme(Scheme scheme) {
  switch (scheme) {
    case Scheme::CatmullClark: return Sdc::SCHEME_CATMARK;
    case Scheme::Loop: return Sdc::SCHEME_LOOP;
    case Scheme::Bilinear: return Sdc::SCHEME_BILINEAR;
  }
  return Sdc::SCHEME_CATMARK;
}

Sdc::Options sdc_options(const Cage& cage) {
  Sdc::Options options;
  switch (cage.boundary) {
    case BoundaryInterpolation::None: options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_NONE); break;
    case BoundaryInterpolation::EdgeOnly: options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY); break;
    case BoundaryInterpolation::EdgeAndCorner: options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER); break;
  }
  options.SetCreasingMethod(cage.crease_method == CreaseMethod::Chaikin ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
  options.SetTriangleSubdivision(cage.triangles == TriangleSubdivision::Smooth ? Sdc::Options::TRI_SUB_SMOOTH
                                                                              : Sdc::Options::TRI_SUB_CATMARK);
  return options;
}

// The base level through Far's TopologyDescriptor (the arrays only need to live during Create).
Far::TopologyRefiner* build_refiner(const Cage& cage) {
  std::vector<int> crease_pairs, corner_vertices, hole_faces;
  std::vector<float> crease_weights, corner_weights;
  for (const Crease& c : cage.creases) {
    crease_pairs.insert(crease_pairs.end(), {c.v0, c.v1});
    crease_weights.push_back(c.sharpness);
  }
  for (const Corner& c : cage.corners) {
    corner_vertices.push_back(c.vertex);
    corner_weights.push_back(c.sharpness);
  }
  for (const Hole& h : cage.holes) hole_faces.push_back(h.face);

  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(cage.positions.size());
  desc.numFaces = cage.face_count();
  desc.numVertsPerFace = cage.face_sizes.data();
  desc.vertIndicesPerFace = cage.face_vertices.data();
  desc.numCreases = static_cast<int>(cage.creases.size());
  desc.creaseVertexIndexPairs = crease_pairs.data();
  desc.creaseWeights = crease_weights.data();
  desc.numCorners = static_cast<int>(cage.corners.size());
  desc.cornerVertexIndices = corner_vertices.data();
  desc.cornerWeights = corner_weights.data();
  desc.numHoles = static_cast<int>(hole_faces.size());
  desc.holeIndices = hole_faces.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  return Factory::Create(desc, Factory::Options(sdc_scheme(cage.scheme), sdc_options(cage)));
}

// A point as Far::PrimvarRefiner interpolates it.
struct Point {
  dvec3 p{0.0};
  void Clear() { p = dvec3(0.0); }
  void AddWithWeight(const Point& src, double weight) { p += weight * src.p; }
};

}  // namespace

SubdivisionSurface::SubdivisionSurface(Cage cage) : cage_(std::move(cage)) {
  validate_cage(cage_);
  refiner_.reset(build_refiner(cage_));
  // Validation leaves nothing for OpenSubdiv to refuse; this is the boundary in case it does.
  if (!refiner_) throw InputError(cage_.source + ": OpenSubdiv could not build the cage's topology");
}

void SubdivisionSurface::set_positions(std::vector<dvec3> positions) {
  PBGI_ASSERT(positions.size() == cage_.positions.size());
  cage_.positions = std::move(positions);
}

ControlMesh SubdivisionSurface::refine_uniform(int level) const {
  if (level < 0 || level > kMaxUniformLevel)
    throw InputError(cage_.source + ": subdivision level " + std::to_string(level) + " is out of range (0 to " +
                     std::to_string(kMaxUniformLevel) + ")");
  // A copy that shares the cached base level, refined here; the cached refiner stays unrefined.
  std::unique_ptr<Far::TopologyRefiner> refined(Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(*refiner_));
  refined->RefineUniform(Far::TopologyRefiner::UniformOptions(level));

  std::vector<Point> points(cage_.positions.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i].p = cage_.positions[i];
  Far::PrimvarRefinerReal<double> primvar(*refined);
  for (int l = 1; l <= level; ++l) {
    std::vector<Point> next(refined->GetLevel(l).GetNumVertices());
    Point* src = points.data();
    Point* dst = next.data();
    primvar.Interpolate(l, src, dst);
    points = std::move(next);
  }

  const Far::TopologyLevel& last = refined->GetLevel(level);
  ControlMesh mesh;
  for (const Point& p : points) mesh.positions.push_back(p.p);
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    Far::ConstIndexArray verts = last.GetFaceVertices(f);
    mesh.face_sizes.push_back(verts.size());
    for (int i = 0; i < verts.size(); ++i) mesh.face_vertices.push_back(verts[i]);
  }
  return mesh;
}

}  // namespace pbgi::scenes::subdivision

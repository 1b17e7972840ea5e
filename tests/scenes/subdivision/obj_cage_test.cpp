// tests scenes/subdivision/obj_cage.h and cage_validation.h: OBJ cages with OpenSubdiv's tags,
// and malformed cages as one clear error naming the file and line.
#include <doctest/doctest.h>

#include "../scenes_test_util.h"
#include "scenes/subdivision/cage_validation.h"
#include "subdivision_test_util.h"

using namespace pbgi::scenes::subdivision;
using pbgi::scenes::subdivision::test::cube_obj;
using pbgi::scenes::subdivision::test::ignore_warning;
using pbgi::scenes::test::error_of;

namespace {

std::string parse_error(const std::string& text, const std::string& name = "cage.obj") {
  return error_of([&] { parse_obj_cage(text, name, ignore_warning); });
}

}  // namespace

TEST_CASE("OBJ cage: vertices, faces and OpenSubdiv's tags") {
  Cage cage = parse_obj_cage(cube_obj("t crease 3/1/0 0 1 3 2.5\nt corner 2/2/0 4 5 10 0.5\nt hole 1/0/0 2\n"
                                      "t interpolateboundary 1/0/0 1\nt creasemethod 0/0/1 chaikin\n"),
                             "cube.obj", ignore_warning);
  CHECK(cage.positions.size() == 8);
  CHECK(cage.face_count() == 6);
  CHECK(cage.face_vertices[0] == 0);
  CHECK(cage.face_lines[0] == 9);
  REQUIRE(cage.creases.size() == 2);  // a chain of 3 vertices is 2 edges
  CHECK(cage.creases[1].v0 == 1);
  CHECK(cage.creases[1].v1 == 3);
  CHECK(cage.creases[1].sharpness == 2.5f);
  REQUIRE(cage.corners.size() == 2);
  CHECK(cage.corners[1].vertex == 5);
  CHECK(cage.corners[1].sharpness == 0.5f);
  REQUIRE(cage.holes.size() == 1);
  CHECK(cage.holes[0].face == 2);
  CHECK(cage.boundary == BoundaryInterpolation::EdgeAndCorner);
  CHECK(cage.crease_method == CreaseMethod::Chaikin);
}

TEST_CASE("OBJ cage: v/vt/vn items and negative indices name the same vertices") {
  Cage a = parse_obj_cage("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2//1 3/1\n", "a.obj", ignore_warning);
  Cage b = parse_obj_cage("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", "b.obj", ignore_warning);
  CHECK(a.face_vertices == std::vector<int>{0, 1, 2});
  CHECK(b.face_vertices == a.face_vertices);
}

TEST_CASE("OBJ cage: the scheme comes from the caller, a scheme tag, the file name, then Catmull-Clark") {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  CHECK(parse_obj_cage(tri, "x.obj", ignore_warning).scheme == Scheme::CatmullClark);
  CHECK(parse_obj_cage(tri, "dir/loop_x.obj", ignore_warning).scheme == Scheme::Loop);
  CHECK(parse_obj_cage(tri, "dir/bilinear_x.obj", ignore_warning).scheme == Scheme::Bilinear);
  CHECK(parse_obj_cage(tri + "t scheme 0/0/1 bilinear\n", "loop_x.obj", ignore_warning).scheme == Scheme::Bilinear);
  CHECK(parse_obj_cage(tri + "t scheme 0/0/1 bilinear\n", "loop_x.obj", ignore_warning, Scheme::Loop).scheme == Scheme::Loop);
}

TEST_CASE("OBJ cage: an unknown tag is a warning naming the line") {
  std::string warning;
  parse_obj_cage(cube_obj("t facevaryinginterpolateboundary 1/0/0 1\n"), "cube.obj", [&](const std::string& w) { warning = w; });
  CHECK(warning == "cube.obj:15: tag 'facevaryinginterpolateboundary' is not supported, ignored");
}

TEST_CASE("OBJ cage: malformed files are one error naming the file and line") {
  const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  CHECK(parse_error(square + "f 1 2 5\n") == "cage.obj:5: vertex index 5 is out of range (4 vertices so far)");
  CHECK(parse_error(square + "f 0 1 2\n") == "cage.obj:5: vertex index 0 (OBJ indices start at 1)");
  CHECK(parse_error(square + "f 1 2 x\n") == "cage.obj:5: malformed vertex index 'x'");
  CHECK(parse_error(square + "f 1 2\n") == "cage.obj:5: a face needs at least 3 vertices, this one has 2");
  CHECK(parse_error(square + "f 1 2 2 3\n") == "cage.obj:5: vertex 2 appears twice in the face");
  CHECK(parse_error("v 0 0\n") == "cage.obj:1: a vertex needs 3 coordinates (v x y z)");
  CHECK(parse_error("v 0 nan 0\n") == "cage.obj:1: coordinate 'nan' is not finite");
  CHECK(parse_error("v 0 1e999 0\n") == "cage.obj:1: malformed coordinate '1e999'");
  CHECK(parse_error("v 0 0 0\n") == "cage.obj: the cage has no faces");
  CHECK(parse_error(square + "f 1 2 3 4\n", "loop_square.obj") ==
        "loop_square.obj:5: the Loop scheme needs triangles, this face has 4 vertices");
}

TEST_CASE("OBJ cage: faces wound against each other are refused, non-manifold fans are accepted") {
  const std::string flipped = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n";
  CHECK(parse_error(flipped) == "cage.obj:6: edge 2-3 runs the same way in the face on line 5 (the two faces are wound against each other)");
  // Three triangles on the edge 1-2: OpenSubdiv's non-manifold topology, made a sharp edge.
  const std::string fin = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
  CHECK(parse_error(fin) == "");
}

TEST_CASE("OBJ cage: tags out of range are one error naming the line") {
  CHECK(parse_error(cube_obj("t crease 2/1/0 0 5 1\n"), "cube.obj") == "cube.obj:15: crease 0 5: the vertices share no edge");
  CHECK(parse_error(cube_obj("t crease 2/1/0 0 1 -1\n"), "cube.obj") ==
        "cube.obj:15: sharpness -1.000000 is out of range (must be a finite number >= 0)");
  CHECK(parse_error(cube_obj("t corner 1/1/0 8 1\n"), "cube.obj") == "cube.obj:15: corner vertex 8 is out of range (8 vertices)");
  CHECK(parse_error(cube_obj("t hole 1/0/0 6\n"), "cube.obj") == "cube.obj:15: hole face 6 is out of range (6 faces)");
  CHECK(parse_error(cube_obj("t interpolateboundary 1/0/0 3\n"), "cube.obj") ==
        "cube.obj:15: interpolateboundary 3 is out of range (0 none, 1 edge and corner, 2 edge only)");
  CHECK(parse_error(cube_obj("t crease 2/1/0 0 1\n"), "cube.obj") ==
        "cube.obj:15: tag crease: counts 2/1/0 call for 3 arguments, the line has 2");
  CHECK(parse_error(cube_obj("t crease 2-1-0 0 1 1\n"), "cube.obj") ==
        "cube.obj:15: tag crease: malformed counts '2-1-0' (expected ints/floats/strings)");
  CHECK(parse_error(cube_obj("t crease 2/1/0 0 x 1\n"), "cube.obj") == "cube.obj:15: malformed integer argument 'x'");
  CHECK(parse_error(cube_obj("t scheme 0/0/1 sqrt3\n"), "cube.obj") ==
        "cube.obj:15: scheme 'sqrt3' is unknown (catmark, loop or bilinear)");
  CHECK(parse_error(cube_obj("t creasemethod 0/0/1 sharp\n"), "cube.obj") ==
        "cube.obj:15: creasemethod 'sharp' is unknown (normal or chaikin)");
}

TEST_CASE("OBJ cage: a missing file or a folder is an error naming it") {
  CHECK(error_of([] { read_obj_cage_file("/nonexistent/cage.obj", ignore_warning); }) == "/nonexistent/cage.obj: no such file");
  CHECK(error_of([] { read_obj_cage_file(PBGI_ASSETS_DIR "/bad", ignore_warning); }) == PBGI_ASSETS_DIR "/bad: is a folder, not a scene file");
}

TEST_CASE("OBJ cage: every OpenSubdiv shape in tests/assets reads") {
  for (const std::string& shape : pbgi::scenes::subdivision::test::kShapes) {
    CAPTURE(shape);
    Cage cage = pbgi::scenes::subdivision::test::shape_cage(shape);
    CHECK(cage.face_count() > 0);
  }
}

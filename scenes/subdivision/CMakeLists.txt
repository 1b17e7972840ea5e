# pbgi_subdivision: subdivision surfaces through OpenSubdiv (control cages from OBJ files, uniform
# refinement, Bfr limit tessellation, the cage as a renderable scene). Depends on pbgi_scenes.
# OpenSubdiv is the imported target pbgi_system::opensubdiv (cmake/opensubdiv.cmake says why it is
# not found through its own CMake package).

add_library(pbgi_subdivision
  cage.cpp
  cage_gi_builder.cpp
  cage_scene.cpp
  cage_validation.cpp
  edge_rates.cpp
  gltf_subdivision.cpp
  limit_tessellation.cpp
  obj_cage.cpp
  subdivision_surface.cpp)
target_link_libraries(pbgi_subdivision PUBLIC pbgi_scenes pbgi_system::opensubdiv)
pbgi_install_module(pbgi_subdivision subdivision HEADERS)

# Deterministic cos, sin, cosf, sincos, sincosf for libosdCPU.so (osd_trigonometry.h): compiled
# into every target that links pbgi_subdivision, as its own object, so each executable defines
# and exports them and the dynamic linker binds OpenSubdiv's calls there instead of glibc's.
# Installed, the file is in share/pbgi/sources and a program built against the package compiles it.
target_sources(pbgi_subdivision INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/osd_trigonometry.cpp>
  $<INSTALL_INTERFACE:$<INSTALL_PREFIX>/${PBGI_INSTALL_SOURCEDIR}/scenes/subdivision/osd_trigonometry.cpp>)
install(FILES osd_trigonometry.cpp DESTINATION ${PBGI_INSTALL_SOURCEDIR}/scenes/subdivision)

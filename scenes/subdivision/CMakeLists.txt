# pbgi_subdivision: subdivision surfaces through OpenSubdiv (control cages from OBJ files, uniform
# refinement, Bfr limit tessellation, the cage as a renderable scene). Depends on pbgi_scenes.
#
# Debian's OpenSubdivConfig.cmake names libosdCPU.a, which libosd-dev does not ship, so
# find_package(OpenSubdiv) fails: use the shared library and the headers directly. Only Sdc,
# Vtr, Far and Bfr are used; they run no threads of their own (the OpenMP evaluators of Osd are
# not called).
find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
find_path(OSD_INCLUDE_DIR opensubdiv/version.h REQUIRED)
add_library(pbgi_opensubdiv INTERFACE)
target_include_directories(pbgi_opensubdiv SYSTEM INTERFACE ${OSD_INCLUDE_DIR})
target_link_libraries(pbgi_opensubdiv INTERFACE ${OSD_CPU_LIBRARY})

add_library(pbgi_subdivision
  cage.cpp
  cage_gi_builder.cpp
  cage_scene.cpp
  cage_validation.cpp
  edge_rates.cpp
  gltf_subdivision.cpp
  limit_tessellation.cpp
  obj_cage.cpp
  obj_kind.cpp
  subdivision_surface.cpp)
target_link_libraries(pbgi_subdivision PUBLIC pbgi_scenes pbgi_opensubdiv)

# Deterministic cos, sin, cosf, sincos, sincosf for libosdCPU.so (osd_trigonometry.h): compiled
# into every target that links pbgi_subdivision, as its own object, so each executable defines
# and exports them and the dynamic linker binds OpenSubdiv's calls there instead of glibc's.
target_sources(pbgi_subdivision INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/osd_trigonometry.cpp)

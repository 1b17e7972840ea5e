# pbgi_reference: the path-traced ground truth of a posed scene (reference/path_tracer.h), the
# PBGI transfer with ray-cast visibility (reference/visibility_transfer.h), and their ray-traced
# scene (Embree 3, Debian libembree-dev; docs/dependencies.md). Depends on core, scenes, gi (the
# default light, the spot falloff, the solver's conventions) and shading (the camera
# projection); only the command-line program and the tests link it, so the renderer's libraries
# do not need Embree.
find_package(embree 3 REQUIRED)
add_library(pbgi_reference
  camera_rays.cpp
  emitters.cpp
  path_tracer.cpp
  progress.cpp
  punctual_lights.cpp
  ray_scene.cpp
  surface.cpp
  visibility_transfer.cpp)
target_link_libraries(pbgi_reference PUBLIC pbgi_core pbgi_scenes pbgi_gi pbgi_shading PRIVATE embree)

# pbgi_gi: PBGI samples, their placement on a scene, and the solver. Depends on core and scenes.
add_library(pbgi_gi
  cage_samples.cpp
  cluster_tree.cpp
  dipole.cpp
  hierarchical_solver.cpp
  hierarchy.cpp
  hierarchy_packet.cpp
  light_samples.cpp
  placement_cache.cpp
  proxy_artist.cpp
  proxy_mesh.cpp
  proxy_placement.cpp
  proxy_triangle_bvh.cpp
  proxy_upsampling.cpp
  sample_placement.cpp
  solver.cpp
  subsurface.cpp
)
# meshoptimizer's simplifier (proxy meshes, gi/proxy_mesh.h) is built from source in
# third_party/meshoptimizer, with the project's floating-point flags.
target_link_libraries(pbgi_gi PUBLIC pbgi_core pbgi_scenes PRIVATE pbgi_meshoptimizer)
pbgi_install_module(pbgi_gi gi HEADERS)

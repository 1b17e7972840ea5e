# pbgi_shading: the talk's shader and the frame renderer. Depends on core, scenes, raster, gi.
add_library(pbgi_shading
  per_pixel_gi.cpp
  projection.cpp
  renderer.cpp
  sample_view.cpp)
target_link_libraries(pbgi_shading PUBLIC pbgi_core pbgi_scenes pbgi_raster pbgi_gi)

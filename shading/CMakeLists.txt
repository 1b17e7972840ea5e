# pbgi_shader: the talk's shader on lanes of pixels (shading/shader_lanes.h). Depends on core
# only, so the rasterizer's benchmark links it without the renderer.
add_library(pbgi_shader shader_lanes.cpp)
target_link_libraries(pbgi_shader PUBLIC pbgi_core)
pbgi_install_module(pbgi_shader shader)

# pbgi_shading: the talk's shader and the frame renderer. Depends on core, scenes, raster, gi.
add_library(pbgi_shading
  per_pixel_gi.cpp
  projection.cpp
  renderer.cpp
  sample_view.cpp
  vertex_stream.cpp)
target_link_libraries(pbgi_shading PUBLIC pbgi_core pbgi_scenes pbgi_raster pbgi_gi pbgi_shader)
# (shading/'s headers, shader_lanes.h among them)
pbgi_install_module(pbgi_shading shading HEADERS)

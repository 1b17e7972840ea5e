# The tile rasterizer. Depends only on pbgi_core.
add_library(pbgi_raster
  clip.cpp
  frontend.cpp
  rasterizer.cpp
  setup.cpp
  tile.cpp)
target_link_libraries(pbgi_raster PUBLIC pbgi_core)
pbgi_install_module(pbgi_raster raster HEADERS)

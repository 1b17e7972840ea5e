pbgi_add_test(NAME raster_tests
  SOURCES alpha_test.cpp clip_test.cpp frontend_test.cpp rasterizer_test.cpp tile_test.cpp
  LIBS pbgi_raster)

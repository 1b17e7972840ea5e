# pbgi_core: what every module shares. pbgi_image_io: image files, for the program and the tests
# (the renderer itself produces an in-memory Image). PNG is compiled in (stb, zlib); float images
# (EXR) go through pbgi_float_image_module, OpenImageIO in a shared module that pbgi_image_io
# loads with dlopen when one is first read or written (core/float_image_module.h).
add_library(pbgi_core
  allocator.cpp
  detmath.cpp
  error_ramp.cpp
  fp_environment.cpp
  image.cpp
  image_compare.cpp
  memory_budget.cpp
  thread_pool.cpp)
target_include_directories(pbgi_core PUBLIC ${PROJECT_SOURCE_DIR})
# GLM_FORCE_PURE: no SIMD intrinsics inside GLM, so vector arithmetic is plain scalar IEEE code.
target_compile_definitions(pbgi_core PUBLIC GLM_FORCE_PURE GLM_FORCE_CTOR_INIT)
target_link_libraries(pbgi_core PUBLIC glm::glm Threads::Threads)

if(NOT PBGI_RENDERER_ONLY)
  add_library(pbgi_float_image_module MODULE float_image_module.cpp)
  target_include_directories(pbgi_float_image_module PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(pbgi_float_image_module PRIVATE PkgConfig::OIIO)

  find_package(ZLIB REQUIRED)
  find_path(STB_IMAGE_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
  add_library(pbgi_image_io image_io.cpp png_codec.cpp)
  target_include_directories(pbgi_image_io PRIVATE ${STB_IMAGE_INCLUDE_DIR})
  target_link_libraries(pbgi_image_io PUBLIC pbgi_core PRIVATE ZLIB::ZLIB ${CMAKE_DL_LIBS})
  # The module's path in the build tree, where image_io.cpp loads it from.
  target_compile_definitions(pbgi_image_io PRIVATE PBGI_FLOAT_IMAGE_MODULE="$<TARGET_FILE:pbgi_float_image_module>")
  add_dependencies(pbgi_image_io pbgi_float_image_module)
endif()

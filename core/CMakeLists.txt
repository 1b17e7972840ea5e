# pbgi_core: what every module shares. pbgi_image_io: image files through OpenImageIO, for the
# program and the tests (the renderer itself produces an in-memory Image and needs no OIIO).
add_library(pbgi_core
  allocator.cpp
  detmath.cpp
  fp_environment.cpp
  image.cpp
  memory_budget.cpp
  thread_pool.cpp)
target_include_directories(pbgi_core PUBLIC ${PROJECT_SOURCE_DIR})
# GLM_FORCE_PURE: no SIMD intrinsics inside GLM, so vector arithmetic is plain scalar IEEE code.
target_compile_definitions(pbgi_core PUBLIC GLM_FORCE_PURE GLM_FORCE_CTOR_INIT)
target_link_libraries(pbgi_core PUBLIC glm::glm Threads::Threads)

if(NOT PBGI_RENDERER_ONLY)
  add_library(pbgi_image_io image_io.cpp)
  target_link_libraries(pbgi_image_io PUBLIC pbgi_core PRIVATE PkgConfig::OIIO)
endif()

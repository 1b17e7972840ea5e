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
  input_file.cpp
  memory_budget.cpp
  thread_pool.cpp)
# Headers are included from the repository's root ("core/math.h"); installed, from include/pbgi.
target_include_directories(pbgi_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pbgi>)
# A program built against the installed package compiles the headers' inline code with the
# flags this build uses everywhere (top-level CMakeLists.txt): an inline function compiled with
# contraction in the user's code could be the copy the linker keeps for the library's calls too.
target_compile_features(pbgi_core PUBLIC cxx_std_20)
target_compile_options(pbgi_core INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off -fno-fast-math>)
# GLM_FORCE_PURE: no SIMD intrinsics inside GLM, so vector arithmetic is plain scalar IEEE code.
target_compile_definitions(pbgi_core PUBLIC GLM_FORCE_PURE GLM_FORCE_CTOR_INIT)
target_link_libraries(pbgi_core PUBLIC glm::glm Threads::Threads)
pbgi_install_module(pbgi_core core HEADERS)

if(NOT PBGI_RENDERER_ONLY)
  add_library(pbgi_float_image_module MODULE float_image_module.cpp)
  target_include_directories(pbgi_float_image_module PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(pbgi_float_image_module PRIVATE PkgConfig::OIIO)

  find_package(ZLIB REQUIRED)
  find_path(STB_IMAGE_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
  add_library(pbgi_image_io image_io.cpp png_codec.cpp)
  target_include_directories(pbgi_image_io PRIVATE ${STB_IMAGE_INCLUDE_DIR})
  target_link_libraries(pbgi_image_io PUBLIC pbgi_core PRIVATE ZLIB::ZLIB ${CMAKE_DL_LIBS})
  add_dependencies(pbgi_image_io pbgi_float_image_module)
  # Where image_io.cpp loads the module from: core/float_image_module_path.cpp, compiled into each
  # target that links pbgi_image_io, says the build tree's module for this build's programs and
  # the installed one (lib/pbgi) for a program built against the installed package.
  set(module_path ${CMAKE_INSTALL_LIBDIR}/pbgi/${CMAKE_SHARED_MODULE_PREFIX}pbgi_float_image_module${CMAKE_SHARED_MODULE_SUFFIX})
  target_sources(pbgi_image_io INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/float_image_module_path.cpp>
    $<INSTALL_INTERFACE:$<INSTALL_PREFIX>/${PBGI_INSTALL_SOURCEDIR}/core/float_image_module_path.cpp>)
  target_compile_definitions(pbgi_image_io INTERFACE
    $<BUILD_INTERFACE:PBGI_FLOAT_IMAGE_MODULE="$<TARGET_FILE:pbgi_float_image_module>">
    $<INSTALL_INTERFACE:PBGI_FLOAT_IMAGE_MODULE="$<INSTALL_PREFIX>/${module_path}">)

  pbgi_install_module(pbgi_image_io image_io)
  install(TARGETS pbgi_float_image_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/pbgi)
  install(FILES float_image_module_path.cpp DESTINATION ${PBGI_INSTALL_SOURCEDIR}/core)
endif()

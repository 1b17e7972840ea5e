# pbgi: point-based global illumination (Bunnell 2010) on a deterministic CPU tile rasterizer.
#
# Targets and their one-way dependencies (see README "Code map"):
#   pbgi_core    <- everything (math aliases, deterministic math, thread pool, images, errors)
#   pbgi_scenes  <- core            (glTF loading, the embedded Cornell box)
#   pbgi_subdivision <- scenes      (OpenSubdiv cages: OBJ input, refinement, limit tessellation)
#   pbgi_raster  <- core            (tile rasterizer: coverage, depth, barycentrics)
#   pbgi_gi      <- core, scenes    (sample placement, PBGI solver)
#   pbgi_shading <- core, raster, gi, scenes (the talk's shader, the frame renderer)
#   pbgi_reference <- core, scenes, gi, shading (the path-traced ground truth, Embree 3)
#   pbgi         <- shading, reference (command-line program, cli/)
# `cmake --install` installs every library but the program's as the CMake package pbgi, with
# pbgi::pbgi for the whole renderer (cmake/install.cmake, docs/library.md).
cmake_minimum_required(VERSION 3.25)
project(pbgi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Determinism: every image must be bit-identical on any machine and compiler. Fused multiply-add
# contraction changes rounding between instruction sets, and fast-math lets the compiler reorder
# arithmetic, so both are off for every target. The check below refuses a build that sneaks them in.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)
foreach(flags_var CMAKE_CXX_FLAGS CMAKE_C_FLAGS CMAKE_CXX_FLAGS_RELEASE CMAKE_CXX_FLAGS_DEBUG
                  CMAKE_CXX_FLAGS_RELWITHDEBINFO)
  if("${${flags_var}}" MATCHES "f[a]st-math|-O[f]ast|ffp-contract=(f[a]st|on)")
    message(FATAL_ERROR "${flags_var}='${${flags_var}}' breaks bit-identical images")
  endif()
endforeach()

# PBGI_RENDERER_ONLY builds the renderer's libraries and tests/determinism/render_hash alone,
# without OpenImageIO or doctest: what tests/determinism/matrix.sh cross-builds for aarch64.
option(PBGI_RENDERER_ONLY "Build only the renderer libraries and render_hash" OFF)

# PBGI_FUZZ builds the libFuzzer harnesses of fuzz/ (docs/fuzzing.md), with clang only: every
# target is then compiled with AddressSanitizer, UndefinedBehaviorSanitizer (stopping at the first
# report) and libFuzzer's coverage instrumentation. tests/sanitizers.sh runs the test suite in
# such a build too.
option(PBGI_FUZZ "Build the libFuzzer harnesses (clang), everything with ASan and UBSan" OFF)
if(PBGI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR PBGI_RENDERER_ONLY)
    message(FATAL_ERROR "PBGI_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++) and the full build")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
include(cmake/opensubdiv.cmake)
if(NOT PBGI_RENDERER_ONLY)
  find_package(PkgConfig REQUIRED)
  # Debian's OpenImageIOConfig.cmake lists /usr/include/opencv4 and fails without OpenCV: use pkg-config.
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
endif()

enable_testing()
include(GNUInstallDirs)
include(cmake/install.cmake)

add_subdirectory(third_party/meshoptimizer)  # built here with our flags: see its CMakeLists.txt
add_subdirectory(core)
add_subdirectory(scenes)
add_subdirectory(scenes/subdivision)
add_subdirectory(raster)
add_subdirectory(gi)
add_subdirectory(shading)
pbgi_install_package()
if(PBGI_RENDERER_ONLY)
  add_subdirectory(tests/determinism)
else()
  # The third-party files the tests and benchmarks read, in the repository (tests/assets/README.md).
  add_library(pbgi_test_assets INTERFACE)
  target_compile_definitions(pbgi_test_assets INTERFACE PBGI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/tests/assets")
  add_subdirectory(reference)
  add_subdirectory(cli)
  add_subdirectory(bench)
  add_subdirectory(tests)
  if(PBGI_FUZZ)
    add_subdirectory(fuzz)
  endif()
endif()

# render_scene: a program of its own that uses the installed pbgi library (docs/library.md).
#   cmake -S examples/render_scene -B render_scene-build -DCMAKE_PREFIX_PATH=<pbgi's install prefix>
#   cmake --build render_scene-build
cmake_minimum_required(VERSION 3.25)
project(render_scene LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(pbgi 0.1 CONFIG REQUIRED)

add_executable(render_scene main.cpp)
# pbgi::pbgi brings the headers, the libraries and what they need (C++20, the floating-point flags).
target_link_libraries(render_scene PRIVATE pbgi::pbgi)

# Tests mirror the source tree: tests/raster/*_test.cpp tests raster/, and so on. Each folder
# builds one doctest executable registered with CTest.
find_package(doctest REQUIRED)
include(doctest)

# pbgi_add_test(NAME <name> SOURCES <files...> LIBS <targets...>)
function(pbgi_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE doctest::doctest pbgi_test_assets ${T_LIBS})
  target_compile_definitions(${T_NAME} PRIVATE
    PBGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PBGI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # CTest lists are ';'-separated: doctest_discover_tests splits a test case named "a; b" into
  # two CTest tests whose filters match nothing, and both pass without running it. Refuse them.
  foreach(source ${T_SOURCES})
    file(READ ${source} text)
    string(REGEX MATCH "TEST_CASE\\(\"[^\"]*;" bad "${text}")
    if(bad)
      message(FATAL_ERROR "${source}: a TEST_CASE name contains ';', which CTest would split so that the case never runs")
    endif()
  endforeach()
  doctest_discover_tests(${T_NAME} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

add_subdirectory(core)
foreach(module raster gi shading scenes reference cli determinism fuzz docs install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

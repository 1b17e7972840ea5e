pbgi_add_test(NAME shading_tests SOURCES assets_test.cpp determinism_test.cpp furnace_render_test.cpp shader_test.cpp shader_lanes_test.cpp projection_test.cpp
                     light_only_test.cpp per_pixel_test.cpp sample_view_test.cpp solve_scene_test.cpp subsurface_render_test.cpp vertex_gather_test.cpp
                     frame_coherence_test.cpp vertex_stream_test.cpp LIBS pbgi_shading)

# Golden images: one test per line of golden/manifest.txt renders that scene and compares it
# exactly, on decoded pixels, with golden/<name>.png. Regenerate all of them with
#   cmake --build build --target update-goldens
add_executable(golden_check golden_check.cpp)
target_link_libraries(golden_check PRIVATE pbgi_shading pbgi_subdivision pbgi_image_io)

file(STRINGS ${PROJECT_SOURCE_DIR}/golden/manifest.txt golden_lines REGEX "^[^#]")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/golden/manifest.txt)
foreach(line IN LISTS golden_lines)
  string(REGEX MATCH "^[^ \t]+" golden_name "${line}")
  add_test(NAME golden.${golden_name}
           COMMAND golden_check --name ${golden_name} --source-dir ${PROJECT_SOURCE_DIR}
                   --out-dir ${PROJECT_BINARY_DIR}/golden-failures)
endforeach()

add_custom_target(update-goldens
  COMMAND ${CMAKE_COMMAND} -E env PBGI_UPDATE_GOLDENS=1 ${CMAKE_CTEST_COMMAND} --test-dir ${PROJECT_BINARY_DIR} -R "^golden\\." --output-on-failure
  DEPENDS golden_check
  COMMENT "Regenerating golden/*.png: look at every image before committing it")

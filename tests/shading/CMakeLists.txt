pbgi_add_test(NAME shading_tests SOURCES determinism_test.cpp furnace_render_test.cpp shader_test.cpp projection_test.cpp LIBS pbgi_shading)

# Golden images: each pbgi_add_golden() renders a scene and compares it exactly, on decoded
# pixels, with golden/<NAME>.png. Regenerate all of them with
#   cmake --build build --target update-goldens
add_executable(golden_check golden_check.cpp)
target_link_libraries(golden_check PRIVATE pbgi_shading pbgi_image_io)

function(pbgi_add_golden NAME)
  cmake_parse_arguments(G "" "SCENE;WIDTH;HEIGHT;SAMPLES" "" ${ARGN})
  set(args --name ${NAME} --golden-dir ${PROJECT_SOURCE_DIR}/golden --out-dir ${PROJECT_BINARY_DIR}/golden-failures
           --width ${G_WIDTH} --height ${G_HEIGHT} --samples ${G_SAMPLES})
  if(G_SCENE)
    list(APPEND args --scene ${G_SCENE})
  endif()
  add_test(NAME golden.${NAME} COMMAND golden_check ${args})
endfunction()

pbgi_add_golden(cornell WIDTH 160 HEIGHT 160 SAMPLES 3000)
pbgi_add_golden(bevy_cornell SCENE ${PROJECT_SOURCE_DIR}/../shared/assets/cornell/bevy/CornellBox.glb
                WIDTH 160 HEIGHT 160 SAMPLES 3000)

add_custom_target(update-goldens
  COMMAND ${CMAKE_COMMAND} -E env PBGI_UPDATE_GOLDENS=1 ${CMAKE_CTEST_COMMAND} --test-dir ${PROJECT_BINARY_DIR} -R "^golden\\." --output-on-failure
  DEPENDS golden_check
  COMMENT "Regenerating golden/*.png: look at every image before committing it")

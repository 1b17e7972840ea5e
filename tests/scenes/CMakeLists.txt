pbgi_add_test(NAME scenes_tests SOURCES gltf_loader_test.cpp default_scene_test.cpp animation_test.cpp skinning_test.cpp texture_test.cpp tangent_generation_test.cpp subsurface_material_test.cpp group_extras_test.cpp pbgi_extras_test.cpp obj_scene_test.cpp polygon_triangulation_test.cpp LIBS pbgi_scenes)
add_subdirectory(subdivision)

# The generated city (scenes/city/make_city.py, the scale benchmark's scene): deterministic, a valid
# .glb of about the asked-for size, rendered lit.
find_program(PBGI_PYTHON3 python3)
if(PBGI_PYTHON3)
  add_test(NAME "city: the generator writes the same valid glb twice and pbgi renders it lit"
           COMMAND ${PBGI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/city_test.py $<TARGET_FILE:pbgi>
                   ${PROJECT_SOURCE_DIR}/scenes/city/make_city.py ${CMAKE_CURRENT_BINARY_DIR}/city)
endif()

pbgi_add_test(NAME scenes_tests SOURCES gltf_loader_test.cpp default_scene_test.cpp animation_test.cpp skinning_test.cpp texture_test.cpp tangent_generation_test.cpp LIBS pbgi_scenes)
add_subdirectory(subdivision)

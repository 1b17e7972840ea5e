pbgi_add_test(NAME scenes_tests SOURCES gltf_loader_test.cpp default_scene_test.cpp LIBS pbgi_scenes)

pbgi_add_test(NAME reference_tests SOURCES path_tracer_test.cpp ray_scene_test.cpp LIBS pbgi_reference)

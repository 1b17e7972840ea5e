pbgi_add_test(NAME core_tests SOURCES detmath_test.cpp detmath_lanes_test.cpp fp_environment_test.cpp thread_pool_test.cpp image_test.cpp memory_budget_test.cpp LIBS pbgi_core pbgi_image_io)

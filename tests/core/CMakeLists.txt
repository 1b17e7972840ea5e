pbgi_add_test(NAME core_tests SOURCES detmath_test.cpp LIBS pbgi_core)

pbgi_add_test(NAME cli_tests SOURCES options_test.cpp program_test.cpp batch_test.cpp LIBS pbgi_cli pbgi_image_io)
# program_test runs the real `pbgi` binary.
add_dependencies(cli_tests pbgi)
target_compile_definitions(cli_tests PRIVATE PBGI_PROGRAM="$<TARGET_FILE:pbgi>")

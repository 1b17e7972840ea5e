# The inputs the fuzz harnesses found (tests/assets/fuzz-regressions/), run through the
# harnesses' own functions (fuzz/inputs.cpp, compiled here: fuzz/ itself is built only with
# -DPBGI_FUZZ=ON).
pbgi_add_test(NAME fuzz_regression_tests SOURCES regression_test.cpp ${PROJECT_SOURCE_DIR}/fuzz/inputs.cpp
              LIBS pbgi_cli pbgi_shading pbgi_subdivision)

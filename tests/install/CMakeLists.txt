# The installed package (docs/library.md): `cmake --install` of this build into a temporary
# prefix, examples/render_scene configured and built against it alone, its images compared with
# the program's. 12 s on a quiet 2-core Zen 5, Debian 12, 19 s at a load average of 13
# (ctest --test-dir build -R Install), most of it compiling the example.
set(example_flags "")
if(PBGI_FUZZ)
  # (the installed libraries are instrumented: their user links the sanitizers' run-time)
  set(example_flags "-fsanitize=address,undefined")
endif()
set(name "Install: examples/render_scene built against the installed package writes the program's images")
add_test(NAME ${name}
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} "${example_flags}"
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} $<TARGET_FILE:pbgi> ${PROJECT_BINARY_DIR}/install-test)
set_tests_properties(${name} PROPERTIES TIMEOUT 300)

# libFuzzer harnesses (docs/fuzzing.md), built when PBGI_FUZZ is ON, with clang: the top-level
# CMakeLists.txt then compiles every target with ASan, UBSan and libFuzzer's coverage
# (-fsanitize=fuzzer-no-link); each fuzz_<input> here adds libFuzzer's main (-fsanitize=fuzzer)
# to main.cpp, calling pbgi::fuzz::<input> of inputs.h.
add_library(pbgi_fuzz_inputs STATIC inputs.cpp)
target_link_libraries(pbgi_fuzz_inputs PUBLIC pbgi_cli pbgi_shading pbgi_subdivision)
foreach(input gltf obj texture options pipeline)
  add_executable(fuzz_${input} main.cpp)
  target_compile_definitions(fuzz_${input} PRIVATE PBGI_FUZZ_INPUT=${input})
  target_link_libraries(fuzz_${input} PRIVATE pbgi_fuzz_inputs)
  target_link_options(fuzz_${input} PRIVATE -fsanitize=fuzzer)
endforeach()

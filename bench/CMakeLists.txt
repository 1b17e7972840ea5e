# raster_bench: the llvmpipe-bench workload (bench/llvmpipe/bench.c) on pbgi_raster and
# the project's shader (shading/shader.h, and its lanes in pbgi_shader; not the renderer).
# bench/run.sh compares it against Mesa llvmpipe. pbgi_image_io only for the optional PNG of the
# last frame. (-fno-math-errno: its pixel lanes' square roots vectorise; no value changes.)
add_executable(raster_bench raster_bench.cpp)
target_link_libraries(raster_bench PRIVATE pbgi_raster pbgi_shader pbgi_core pbgi_image_io)
target_compile_options(raster_bench PRIVATE -fno-math-errno)

# solve_bench: PBGI solve time per iteration (synthetic scenes and the default scene).
add_executable(solve_bench solve_bench.cpp)
target_link_libraries(solve_bench PRIVATE pbgi_gi pbgi_core)

# hierarchy_bench: the hierarchical solver against brute force (accuracy and speed, 1k-1M samples).
add_executable(hierarchy_bench hierarchy_bench.cpp)
target_link_libraries(hierarchy_bench PRIVATE pbgi_gi pbgi_core pbgi_test_assets)

# subsurface_bench: the subsurface gather's time per translucent set size (gi/subsurface.h).
add_executable(subsurface_bench subsurface_bench.cpp)
target_link_libraries(subsurface_bench PRIVATE pbgi_gi pbgi_core)
# tessellate_bench: OpenSubdiv topology, uniform refinement and Bfr limit tessellation times.
add_executable(tessellate_bench tessellate_bench.cpp)
target_link_libraries(tessellate_bench PRIVATE pbgi_subdivision pbgi_test_assets)

# coherence_bench: frame-to-frame coherence (warm starts, the 1-iteration mode, placement reuse)
# on animated scenes.
add_executable(coherence_bench coherence_bench.cpp)
target_link_libraries(coherence_bench PRIVATE pbgi_shading pbgi_core pbgi_test_assets)
target_compile_definitions(coherence_bench PRIVATE PBGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# proxy_bench: proxy meshes' GI error and solve time against GI on every render vertex, and the
# cost of per-pixel GI per pixel (docs/proxies-and-per-pixel-gi.md).
add_executable(proxy_bench proxy_bench.cpp)
target_compile_definitions(proxy_bench PRIVATE PBGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(proxy_bench PRIVATE pbgi_shading pbgi_subdivision pbgi_test_assets)

# The benchmark's pixel lanes must give the scalar shader's image, byte for byte (the speed it
# reports against llvmpipe is for the same picture): a small frame both ways, compared.
add_test(NAME "raster_bench: the lanes shader writes the scalar shader's image"
         COMMAND sh -c "\"$<TARGET_FILE:raster_bench>\" 331 187 97 1 --threads 3 lanes.png > /dev/null && \"$<TARGET_FILE:raster_bench>\" 331 187 97 1 --threads 3 --scalar-shader scalar.png > /dev/null && cmp lanes.png scalar.png"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# gather_bench: the final gather at render vertices, through the tree and by brute force (speed
# and error), on scenes with many more vertices than solve samples.
add_executable(gather_bench gather_bench.cpp)
target_link_libraries(gather_bench PRIVATE pbgi_gi pbgi_scenes pbgi_core)

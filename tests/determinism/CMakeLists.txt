# render_hash: pixel hashes of the golden scenes for the determinism matrix (matrix.sh).
add_executable(render_hash render_hash.cpp)
target_link_libraries(render_hash PRIVATE pbgi_shading pbgi_subdivision)

pbgi_add_test(NAME gi_tests
  SOURCES
    dipole_test.cpp
    form_factor_test.cpp
    hierarchy_test.cpp
    irradiance_basis_test.cpp
    furnace_test.cpp
    group_solver_test.cpp
    light_samples_test.cpp
    normal_map_test.cpp
    proxy_artist_test.cpp
    proxy_test.cpp
    proxy_triangle_bvh_test.cpp
    row_sum_bound_test.cpp
    shadow_test.cpp
    solver_test.cpp
    subsurface_test.cpp
    two_rooms_test.cpp
  LIBS pbgi_gi)

# GI on subdivision cages needs OpenSubdiv (the cages) and the renderer (the solve).
pbgi_add_test(NAME cage_gi_tests SOURCES cage_samples_test.cpp LIBS pbgi_shading pbgi_subdivision)

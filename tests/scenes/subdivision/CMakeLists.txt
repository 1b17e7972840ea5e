pbgi_add_test(NAME subdivision_tests
  SOURCES obj_cage_test.cpp refinement_test.cpp limit_tessellation_test.cpp edge_rates_test.cpp cage_scene_test.cpp gltf_subdivision_test.cpp
    osd_trigonometry_test.cpp
  LIBS pbgi_subdivision ${CMAKE_DL_LIBS})

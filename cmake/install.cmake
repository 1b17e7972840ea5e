# `cmake --install build --prefix P` (docs/library.md): the renderer's libraries as static
# archives in P/lib, every module's headers in P/include/pbgi/<module>/ (the include directory is
# P/include/pbgi, so "core/math.h" names the same file installed as in the repository), and the
# package pbgi in P/lib/cmake/pbgi: find_package(pbgi CONFIG) gives pbgi::pbgi and one imported
# target per module.
include(CMakePackageConfigHelpers)
set(PBGI_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pbgi)
# Sources an installed target compiles into each of its users' targets (INTERFACE sources).
set(PBGI_INSTALL_SOURCEDIR ${CMAKE_INSTALL_DATADIR}/pbgi/sources)

# pbgi_install_module(<target> <name> [HEADERS]): installs <target> as pbgi::<name> in the export
# set pbgiTargets; with HEADERS, the .h and .inc files of the calling folder too.
function(pbgi_install_module target name)
  cmake_parse_arguments(M "HEADERS" "" "" ${ARGN})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT pbgiTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(M_HEADERS)
    file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.inc)
    file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
    install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pbgi/${folder})
  endif()
endfunction()

# pbgi_install_package(): the umbrella target pbgi::pbgi, the export set, the package files.
# Called once every module is defined.
function(pbgi_install_package)
  # The CLI program is the target `pbgi`; the umbrella library's name inside this build differs.
  add_library(pbgi_library INTERFACE)
  target_link_libraries(pbgi_library INTERFACE pbgi_shading pbgi_subdivision)
  # (PBGI_RENDERER_ONLY builds no image files: the package has no pbgi::image_io then)
  set(PBGI_WITH_IMAGE_IO FALSE)
  if(TARGET pbgi_image_io)
    target_link_libraries(pbgi_library INTERFACE pbgi_image_io)
    set(PBGI_WITH_IMAGE_IO TRUE)
  endif()
  set_target_properties(pbgi_library PROPERTIES EXPORT_NAME pbgi)
  install(TARGETS pbgi_library EXPORT pbgiTargets)
  install(EXPORT pbgiTargets NAMESPACE pbgi:: DESTINATION ${PBGI_INSTALL_CMAKEDIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pbgiConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/pbgiConfig.cmake INSTALL_DESTINATION ${PBGI_INSTALL_CMAKEDIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/pbgiConfigVersion.cmake COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/pbgiConfig.cmake ${PROJECT_BINARY_DIR}/pbgiConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/opensubdiv.cmake
          DESTINATION ${PBGI_INSTALL_CMAKEDIR})
endfunction()

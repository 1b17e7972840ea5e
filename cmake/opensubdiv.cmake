# OpenSubdiv's CPU library (Sdc, Vtr, Far, Bfr) as the imported target pbgi_system::opensubdiv.
# Included by the top-level CMakeLists.txt and by the installed pbgiConfig.cmake, so a project
# that uses the installed library finds OpenSubdiv the way this build does.
#
# Debian's OpenSubdivConfig.cmake names libosdCPU.a, which libosd-dev does not ship, so
# find_package(OpenSubdiv) fails: the shared library and the headers are found directly. Only Sdc,
# Vtr, Far and Bfr are used; they run no threads of their own (the OpenMP evaluators of Osd are
# not called).
if(NOT TARGET pbgi_system::opensubdiv)
  find_library(PBGI_OSD_CPU_LIBRARY osdCPU REQUIRED)
  find_path(PBGI_OSD_INCLUDE_DIR opensubdiv/version.h REQUIRED)
  add_library(pbgi_system::opensubdiv UNKNOWN IMPORTED)
  set_target_properties(pbgi_system::opensubdiv PROPERTIES
    IMPORTED_LOCATION "${PBGI_OSD_CPU_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${PBGI_OSD_INCLUDE_DIR}")
endif()

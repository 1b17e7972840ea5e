# pbgi_scenes: glTF loading and the embedded default scene. Depends on pbgi_core only.

# Embed the default scene's glTF text into the library, so the program runs from any folder.
set(cornell_gltf ${CMAKE_CURRENT_SOURCE_DIR}/cornell/cornell_box.gltf)
set(cornell_header ${CMAKE_CURRENT_BINARY_DIR}/generated/scenes/cornell_box_gltf.h)
add_custom_command(
  OUTPUT ${cornell_header}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${cornell_gltf} -DOUTPUT=${cornell_header} -DSYMBOL=kCornellBoxGltf
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${cornell_gltf} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding the default scene")

add_library(pbgi_scenes
  animation.cpp
  area_light.cpp
  default_scene.cpp
  gltf_accessor.cpp
  gltf_asset.cpp
  gltf_instance.cpp
  gltf_loader.cpp
  group_extras.cpp
  image_header.cpp
  pbgi_extras.cpp
  scene.cpp
  skinning.cpp
  subdivision_extras.cpp
  subsurface_material.cpp
  tangent_frame.cpp
  tangent_generation.cpp
  texture.cpp
  ${cornell_header})
target_include_directories(pbgi_scenes PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# stb_image (header only, compiled into texture.cpp): Debian's libstb-dev puts it in include/stb.
find_path(STB_IMAGE_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(pbgi_scenes PRIVATE ${STB_IMAGE_INCLUDE_DIR})
if(PBGI_FUZZ)
  # stb_image 2.27 copies a PNG's first IDAT chunk of length 0 with memcpy(NULL, data, 0):
  # undefined on paper, no byte touched (docs/fuzzing.md). UBSan's check of it is off here only.
  set_source_files_properties(texture.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
endif()
target_link_libraries(pbgi_scenes PUBLIC pbgi_core TinyGLTF::TinyGLTF)
pbgi_install_module(pbgi_scenes scenes HEADERS)

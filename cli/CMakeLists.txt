# The command-line program `pbgi`. pbgi_cli holds option parsing so tests can reach it.
add_library(pbgi_cli options.cpp sequence.cpp batch.cpp frame_writer.cpp)
target_link_libraries(pbgi_cli PUBLIC pbgi_core)

# pbgi_compare: the `pbgi compare` subcommand (cli/compare_command.h), images against a reference.
add_library(pbgi_compare compare_options.cpp compare_command.cpp)
target_link_libraries(pbgi_compare PUBLIC pbgi_core PRIVATE pbgi_image_io)

add_executable(pbgi main.cpp reference_frame.cpp)
target_link_libraries(pbgi PRIVATE pbgi_cli pbgi_compare pbgi_shading pbgi_subdivision pbgi_image_io pbgi_reference)

pbgi_add_test(NAME cli_tests SOURCES options_test.cpp program_test.cpp obj_program_test.cpp batch_test.cpp bad_input_test.cpp
              reference_option_test.cpp compare_test.cpp
              LIBS pbgi_cli pbgi_image_io)
# program_test runs the real `pbgi` binary.
add_dependencies(cli_tests pbgi)
target_compile_definitions(cli_tests PRIVATE PBGI_PROGRAM="$<TARGET_FILE:pbgi>")

# A sequence split into a Slurm job array on a single-node cluster the test starts and stops
# (munge, slurmctld, slurmd: .ci/install-deps installs them), every frame compared with a local run.
add_test(NAME "Slurm: a --coherence sequence as a job array is the local run, frame for frame"
         COMMAND sh ${PROJECT_SOURCE_DIR}/tests/cli/slurm_test.sh $<TARGET_FILE:pbgi> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/slurm-test)
set_tests_properties("Slurm: a --coherence sequence as a job array is the local run, frame for frame"
                     PROPERTIES TIMEOUT 400)

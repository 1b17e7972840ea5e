# The documentation checked against the code: the command-line page's usage block is the
# program's --help, and every relative link of every markdown file resolves.
add_test(NAME "docs: the command-line block of docs/command-line.md is pbgi --help"
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/help_block_test.sh $<TARGET_FILE:pbgi>
                 ${PROJECT_SOURCE_DIR}/docs/command-line.md)
add_test(NAME "docs: every relative markdown link names a file of the repository and an existing heading"
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/links_test.sh ${PROJECT_SOURCE_DIR})

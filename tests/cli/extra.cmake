# Non-GoogleTest checks of the command line (included from tests/CMakeLists.txt).
#
# The output digests (tests/cli/output_digests.cmake): every file `cotrack run` writes for the
# paper, fleet200 and a lossy run (both engines) and a triggered run (the general simulator),
# compared by SHA-256 (CMake's own file(SHA256)) with tests/cli/data/output_digests.json.
add_test(NAME cli_output_digests
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:cotrack_cli> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/output_digests
                 -P ${PROJECT_SOURCE_DIR}/tests/cli/output_digests.cmake)
set_tests_properties(cli_output_digests PROPERTIES TIMEOUT 900)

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

# MCAP recordings read back by an independent reader from the npm registry (tests/mcap:
# @mcap/core, @foxglove/rosmsg2-serialization; docs/recording.md). npm ci installs the locked
# packages into the build tree once; each check skips (one line) without Node or the packages.
set(mcap_work ${CMAKE_CURRENT_BINARY_DIR}/mcap)
set(mcap_check ${CMAKE_CURRENT_SOURCE_DIR}/mcap/check.sh)
add_test(NAME mcap_npm_install COMMAND ${mcap_check} install ${PROJECT_SOURCE_DIR} ${mcap_work})
set_tests_properties(mcap_npm_install PROPERTIES FIXTURES_SETUP mcap_npm SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS mcap)
add_test(NAME mcap_reader_run COMMAND ${mcap_check} run ${PROJECT_SOURCE_DIR} ${mcap_work} $<TARGET_FILE:cotrack_cli>)
set_tests_properties(mcap_reader_run PROPERTIES FIXTURES_REQUIRED mcap_npm SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS mcap)
# A lockstep sim-time launch (six processes): alone, as tests/launch.
add_test(NAME mcap_reader_launch COMMAND ${mcap_check} launch ${PROJECT_SOURCE_DIR} ${mcap_work} $<TARGET_FILE:cotrack_cli>)
set_tests_properties(mcap_reader_launch PROPERTIES FIXTURES_REQUIRED mcap_npm SKIP_RETURN_CODE 77 TIMEOUT 600
                     RUN_SERIAL TRUE LABELS "mcap;launch")

# The live server (`cotrack view --live`) read by an independent Foxglove client from the npm
# registry (tests/live: @foxglove/ws-protocol, @foxglove/rosmsg2-serialization; docs/viewer.md,
# "Live"), installed like tests/mcap's; each check skips (one line) without Node or the packages.
set(live_work ${CMAKE_CURRENT_BINARY_DIR}/live)
set(live_check ${CMAKE_CURRENT_SOURCE_DIR}/live/check.sh)
add_test(NAME live_npm_install COMMAND ${live_check} install ${PROJECT_SOURCE_DIR} ${live_work})
set_tests_properties(live_npm_install PROPERTIES FIXTURES_SETUP live_npm SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS live)
# A lockstep sim-time launch (six processes) and the server: alone, as tests/launch.
add_test(NAME live_foxglove_client COMMAND ${live_check} client ${PROJECT_SOURCE_DIR} ${live_work} $<TARGET_FILE:cotrack_cli>)
set_tests_properties(live_foxglove_client PROPERTIES FIXTURES_REQUIRED live_npm SKIP_RETURN_CODE 77 TIMEOUT 600
                     RUN_SERIAL TRUE LABELS "live;launch")
add_test(NAME live_launch_view COMMAND ${live_check} launch-view ${PROJECT_SOURCE_DIR} ${live_work} $<TARGET_FILE:cotrack_cli>)
set_tests_properties(live_launch_view PROPERTIES FIXTURES_REQUIRED live_npm SKIP_RETURN_CODE 77 TIMEOUT 600
                     RUN_SERIAL TRUE LABELS "live;launch")

# Included by tests/CMakeLists.txt: every corpus file of tests/fuzz/corpus/<target> replayed
# through its fuzz target as a regression test, with the default compiler and the project's
# library (no libFuzzer needed). The libFuzzer build is tests/fuzz/CMakeLists.txt (scripts/fuzz).
add_executable(cotrack_fuzz_replay ${CMAKE_CURRENT_LIST_DIR}/replay_main.cpp ${CMAKE_CURRENT_LIST_DIR}/targets.cpp
               ${CMAKE_CURRENT_LIST_DIR}/wire_target.cpp)
target_link_libraries(cotrack_fuzz_replay PRIVATE cotrack cotrack_runtime)
foreach(target IN ITEMS scenario expression graph_file sweep_resume wire_message)
  add_test(NAME FuzzReplay.${target}
           COMMAND cotrack_fuzz_replay ${target} ${CMAKE_CURRENT_LIST_DIR}/corpus/${target})
  set_tests_properties(FuzzReplay.${target} PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()

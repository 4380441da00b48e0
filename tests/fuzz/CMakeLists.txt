# libFuzzer targets of cotrack's input readers, built with clang, ASan and UBSan
# (scripts/fuzz configures this folder on its own: cmake -S tests/fuzz -B build/fuzz).
# Only the sources the readers need are compiled, instrumented for coverage.
cmake_minimum_required(VERSION 3.25)
project(cotrack_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

get_filename_component(COTRACK_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
find_package(CycloneDDS 0.10 REQUIRED)
find_program(COTRACK_IDLC idlc REQUIRED)

option(COTRACK_FUZZ_COVERAGE "Instead: the replay main with source-based coverage (llvm-cov), no sanitizers" OFF)
if(COTRACK_FUZZ_COVERAGE)
  set(FUZZ_FLAGS -fprofile-instr-generate -fcoverage-mapping -O0 -g)
  set(CORE_FLAGS ${FUZZ_FLAGS})
else()
  set(FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1)
  set(CORE_FLAGS ${FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
endif()
add_library(cotrack_fuzz_core STATIC
  ${COTRACK_ROOT}/src/error.cpp
  ${COTRACK_ROOT}/src/io/message_text.cpp
  ${COTRACK_ROOT}/src/io/scenario_file.cpp
  ${COTRACK_ROOT}/src/io/scenario_overrides.cpp
  ${COTRACK_ROOT}/src/io/scenario_schema.cpp
  ${COTRACK_ROOT}/src/io/scenario_sections.cpp
  ${COTRACK_ROOT}/src/io/yaml_guard.cpp
  ${COTRACK_ROOT}/src/io/yaml_reader.cpp
  ${COTRACK_ROOT}/src/leader/expression.cpp
  ${COTRACK_ROOT}/src/graph/digraph.cpp
  ${COTRACK_ROOT}/src/graph/generators.cpp
  ${COTRACK_ROOT}/src/random/splitmix.cpp
  ${COTRACK_ROOT}/src/study/resume.cpp
  ${COTRACK_ROOT}/src/sim/clock_draws.cpp
  ${COTRACK_ROOT}/src/sim/scenario.cpp
  ${COTRACK_ROOT}/src/model/drive.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/targets.cpp)
target_include_directories(cotrack_fuzz_core PUBLIC ${COTRACK_ROOT}/include)

# The wire_message target: the runtime's decoder (src/runtime/cdr.cpp) on the C types idlc
# generates from idl/ (the flags of cmake/runtime.cmake), Cyclone's library uninstrumented.
set(IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/idl)
set(IDL_SOURCES)
file(GLOB_RECURSE IDL_FILES ${COTRACK_ROOT}/idl/*.idl)
foreach(idl IN LISTS IDL_FILES)
  file(RELATIVE_PATH type ${COTRACK_ROOT}/idl ${idl})
  string(REGEX REPLACE "\\.idl$" "" type ${type})
  get_filename_component(dir ${type} DIRECTORY)
  add_custom_command(
    OUTPUT ${IDL_OUT}/${type}.c ${IDL_OUT}/${type}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${IDL_OUT}/${dir}
    COMMAND ${COTRACK_IDLC} -x final -t -I ${COTRACK_ROOT}/idl -o ${IDL_OUT}/${dir} ${idl}
    DEPENDS ${IDL_FILES}
    VERBATIM)
  list(APPEND IDL_SOURCES ${IDL_OUT}/${type}.c)
endforeach()
add_library(cotrack_fuzz_wire STATIC
  ${COTRACK_ROOT}/src/runtime/cdr.cpp
  ${COTRACK_ROOT}/src/runtime/conversions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wire_target.cpp
  ${IDL_SOURCES})
target_include_directories(cotrack_fuzz_wire PUBLIC ${COTRACK_ROOT}/include PRIVATE ${IDL_OUT})
target_compile_options(cotrack_fuzz_wire PUBLIC ${CORE_FLAGS})
target_link_libraries(cotrack_fuzz_wire PUBLIC CycloneDDS::ddsc)
target_link_libraries(cotrack_fuzz_core PUBLIC cotrack_fuzz_wire)
target_compile_options(cotrack_fuzz_core PUBLIC ${CORE_FLAGS})
target_link_libraries(cotrack_fuzz_core PUBLIC
  Eigen3::Eigen Boost::headers yaml-cpp fmt::fmt nlohmann_json::nlohmann_json PkgConfig::MUPARSER Threads::Threads)

if(COTRACK_FUZZ_COVERAGE)
  add_executable(fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  target_link_libraries(fuzz_replay PRIVATE cotrack_fuzz_core)
  target_link_options(fuzz_replay PRIVATE -fprofile-instr-generate)
  return()
endif()

foreach(target IN ITEMS scenario expression graph_file sweep_resume wire_message)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/libfuzzer_main.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE COTRACK_FUZZ_TARGET=${target})
  target_link_libraries(fuzz_${target} PRIVATE cotrack_fuzz_core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# The same replay main as the regression test, for checking a crash input by hand.
add_executable(fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
target_link_libraries(fuzz_replay PRIVATE cotrack_fuzz_core)
target_link_options(fuzz_replay PRIVATE -fsanitize=address,undefined)

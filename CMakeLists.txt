cmake_minimum_required(VERSION 3.25)
project(cotrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COTRACK_BUILD_BENCH "Build the Google Benchmark suite" ON)
# Unity builds: each target's sources compiled in batches of 8 (CMake's UNITY_BUILD). Every
# command-line file instantiates CLI11's header-only parser and every test gtest's, so a batch
# pays for them once: a cold build on 2 cores takes about half the CPU time
# (docs/performance.md, "Build time"). The price: names at file scope — anonymous namespaces,
# statics — must not repeat across a target's files; shared test helpers live in tests/support.
option(COTRACK_UNITY_BUILD "Compile each target's sources in batches (faster cold builds)" ON)
if(COTRACK_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

if(COTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# `#pragma omp simd` marks the fleet engine's vector loops (no OpenMP runtime is used), and
# no multiply-add contraction: a loop's vector body and its scalar remainder must round alike.
add_compile_options(-fopenmp-simd -ffp-contract=off)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)

# ---- the library: one static library per layer (see docs/design.md) ----------
# Each layer links the layer below it, so it may use every layer below and none above
# (cmake/check_layers.cmake fails the build on an #include that runs upward; a test binary
# links only its layer). Explicit source lists: a new file is added here.
set(COTRACK_CORE_LAYERS random model leader graph control sim analysis study io use)
set(COTRACK_random_SOURCES splitmix.cpp ziggurat.cpp)
set(COTRACK_model_SOURCES arc.cpp drive.cpp error_coordinates.cpp pose.cpp rotation.cpp)
set(COTRACK_leader_SOURCES expression.cpp)
set(COTRACK_graph_SOURCES digraph.cpp generators.cpp)
set(COTRACK_control_SOURCES latch_table.cpp robot_controller.cpp)
set(COTRACK_sim_SOURCES
  active_graph.cpp channel.cpp clock_draws.cpp closed_loop.cpp divergence.cpp fleet_engine.cpp
  generated_fleet.cpp leader_path.cpp leader_track.cpp output_schedule.cpp run.cpp sample_clock.cpp
  sampling_grid.cpp scenario.cpp sincos_batch.cpp sincos_batch_avx.cpp)
set(COTRACK_analysis_SOURCES
  assumptions.cpp bodies.cpp certificates.cpp convergence.cpp drive_metrics.cpp follower_errors.cpp
  lyapunov.cpp lyapunov_monitor.cpp quantile.cpp run_metrics.cpp sampling_limit.cpp
  scenario_analysis.cpp spacing.cpp)
set(COTRACK_study_SOURCES compare.cpp period_sweep.cpp resume.cpp sweep.cpp)
set(COTRACK_io_SOURCES
  analysis_json.cpp body_report.cpp mcap_writer.cpp message_text.cpp network_report.cpp run_writer.cpp
  ros_names.cpp scenario_file.cpp scenario_overrides.cpp scenario_ros.cpp scenario_schema.cpp scenario_sections.cpp
  staged_directory.cpp yaml_guard.cpp yaml_reader.cpp)
set(COTRACK_use_SOURCES fleet_run.cpp requests.cpp run_report.cpp)

# The paper scenario is embedded in the binary so `cotrack run` works with no file.
file(READ ${PROJECT_SOURCE_DIR}/scenarios/paper.yaml COTRACK_PAPER_YAML)
configure_file(cmake/embedded_scenarios.hpp.in
               ${PROJECT_BINARY_DIR}/generated/cotrack/embedded_scenarios.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/scenarios/paper.yaml)

# Every #include "cotrack/<layer>/..." in src/, include/ and tests/ points down (docs/design.md).
add_custom_target(cotrack_layer_check
  COMMAND ${CMAKE_COMMAND} -DCOTRACK_ROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "cotrack: includes point down the layers"
  VERBATIM)

# Position-independent, so the Python extension (python/CMakeLists.txt) can link the layers too;
# without semantic interposition the compiler still inlines and calls directly inside them.
function(cotrack_layer_properties target)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  add_dependencies(${target} cotrack_layer_check)
endfunction()

# The bottom: the one error family (include/cotrack/error.hpp), the include directories and the
# external libraries, which every layer gets through it.
add_library(cotrack_base STATIC ${PROJECT_SOURCE_DIR}/src/error.cpp)
cotrack_layer_properties(cotrack_base)
target_include_directories(cotrack_base PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(cotrack_base PUBLIC
  Eigen3::Eigen Boost::headers yaml-cpp fmt::fmt nlohmann_json::nlohmann_json
  PkgConfig::MUPARSER PkgConfig::SLEEF Threads::Threads)

set(_below cotrack_base)
foreach(layer IN LISTS COTRACK_CORE_LAYERS)
  list(TRANSFORM COTRACK_${layer}_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/src/${layer}/)
  add_library(cotrack_${layer} STATIC ${COTRACK_${layer}_SOURCES})
  cotrack_layer_properties(cotrack_${layer})
  target_link_libraries(cotrack_${layer} PUBLIC ${_below})
  set(_below cotrack_${layer})
endforeach()
# The one file that calls SLEEF's AVX functions; it runs only on CPUs with AVX
# (src/sim/sincos_batch.cpp checks), so the rest of the library stays baseline x86-64.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/sim/sincos_batch_avx.cpp PROPERTIES COMPILE_OPTIONS "-mavx")

# `cotrack`: every core layer under one name, for the command line, the Python module and
# the benchmarks (use is the top of the chain and links the rest).
add_library(cotrack INTERFACE)
target_link_libraries(cotrack INTERFACE cotrack_use)

# ---- the runtime: DDS with ROS 2's wire format (docs/runtime.md) -------------
include(cmake/runtime.cmake)

# ---- the viewer: HTTP server and web page (docs/viewer.md) --------------------
include(cmake/view.cmake)

# ---- the command line --------------------------------------------------------
set(COTRACK_APP_SOURCES
  analyze_command.cpp budget.cpp compare_command.cpp fleet_command.cpp launch_command.cpp
  leader_command.cpp main.cpp monitor_command.cpp node_command.cpp plant_command.cpp plot_command.cpp plotting.cpp
  run_command.cpp scenario_args.cpp security_command.cpp sweep_command.cpp terminal.cpp validate_command.cpp
  view_command.cpp)
list(TRANSFORM COTRACK_APP_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/apps/cotrack/)
add_executable(cotrack_cli ${COTRACK_APP_SOURCES})
set_target_properties(cotrack_cli PROPERTIES OUTPUT_NAME cotrack)
target_link_libraries(cotrack_cli PRIVATE cotrack cotrack_runtime cotrack_view CLI11::CLI11)
target_compile_definitions(cotrack_cli PRIVATE COTRACK_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")

# ---- the Python module cotrack._core (docs/python.md) --------------------------
option(COTRACK_PYTHON "Build the Python module (pybind11, Debian's python3)" ON)
if(COTRACK_PYTHON AND NOT COTRACK_SANITIZE)
  add_subdirectory(python)
endif()

# ---- tests -------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

if(COTRACK_BUILD_BENCH AND NOT COTRACK_SANITIZE)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

cmake_minimum_required(VERSION 3.25)
project(cotrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COTRACK_BUILD_BENCH "Build the Google Benchmark suite" ON)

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

# ---- the library: one folder per layer (see docs/design.md) -----------------
file(GLOB_RECURSE COTRACK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
# src/runtime and src/view are libraries of their own (below): the core links neither DDS
# nor an HTTP server.
list(FILTER COTRACK_SOURCES EXCLUDE REGEX "/src/(runtime|view)/")

# The paper scenario is embedded in the binary so `cotrack run` works with no file.
file(READ ${PROJECT_SOURCE_DIR}/scenarios/paper.yaml COTRACK_PAPER_YAML)
configure_file(cmake/embedded_scenarios.hpp.in
               ${PROJECT_BINARY_DIR}/generated/cotrack/embedded_scenarios.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/scenarios/paper.yaml)

add_library(cotrack STATIC ${COTRACK_SOURCES})
# The one file that calls SLEEF's AVX functions; it runs only on CPUs with AVX
# (src/sim/sincos_batch.cpp checks), so the rest of the library stays baseline x86-64.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/sim/sincos_batch_avx.cpp PROPERTIES COMPILE_OPTIONS "-mavx")
target_include_directories(cotrack PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated)
# Position-independent, so the Python extension (python/CMakeLists.txt) can link it too;
# without semantic interposition the compiler still inlines and calls directly inside it.
set_target_properties(cotrack PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(cotrack PRIVATE -fno-semantic-interposition)
target_link_libraries(cotrack PUBLIC
  Eigen3::Eigen Boost::headers yaml-cpp fmt::fmt nlohmann_json::nlohmann_json
  PkgConfig::MUPARSER PkgConfig::SLEEF Threads::Threads)

# ---- the runtime: DDS with ROS 2's wire format (docs/runtime.md) -------------
include(cmake/runtime.cmake)

# ---- the viewer: HTTP server and web page (docs/viewer.md) --------------------
include(cmake/view.cmake)

# ---- the command line --------------------------------------------------------
file(GLOB COTRACK_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/cotrack/*.cpp)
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

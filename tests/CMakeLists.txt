find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/<layer>/*_test.cpp becomes part of one GoogleTest binary per layer, which links
# only that layer's library (and through it the layers below): a test of a layer uses nothing
# above it (cmake/check_layers.cmake checks its includes too). tests/cli runs the command line
# and links only cotrack_model (and below: the random generator of its random scenarios, the
# formation error it recomputes from errors.csv) besides the external headers (JSON, YAML).
set(COTRACK_TEST_LAYERS random model leader graph control sim analysis study io use runtime view cli)
foreach(layer IN LISTS COTRACK_TEST_LAYERS)
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(layer_sources)
    add_executable(test_${layer} ${layer_sources})
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    if(layer STREQUAL "cli")
      target_link_libraries(test_${layer} PRIVATE cotrack_model GTest::gtest_main)
    else()
      target_link_libraries(test_${layer} PRIVATE cotrack_${layer} GTest::gtest_main)
    endif()
    target_compile_definitions(test_${layer} PRIVATE
      COTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      COTRACK_CLI="$<TARGET_FILE:cotrack_cli>")
    add_dependencies(test_${layer} cotrack_cli)
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# Python checks (figures, independent computations) run with Debian's interpreter.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

# The Python module cotrack._core, when it is built (python/CMakeLists.txt).
if(TARGET cotrack_core)
  add_subdirectory(python_api)
endif()

# A layer may add non-GoogleTest checks (e.g. an independent NumPy computation).
foreach(layer IN LISTS COTRACK_TEST_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/extra.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${layer}/extra.cmake)
  endif()
endforeach()

# Fuzz corpora replayed as regression tests (docs/reliability.md).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)

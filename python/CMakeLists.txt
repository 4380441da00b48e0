# cotrack._core: the pybind11 extension over the library (docs/python.md). It sits on top of
# the library, as apps/cotrack does, and is built into <build>/python/cotrack, which
# python/cotrack/__init__.py adds to the package's path (scripts/python sets PYTHONPATH).
# Debian's interpreter: its python3-numpy, -pandas and -distributed are what the module uses.
set(Python3_EXECUTABLE /usr/bin/python3)
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "cotrack: Python module not built (needs python3-dev and pybind11-dev; scripts/setup)")
  return()
endif()

file(GLOB COTRACK_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/_core/*.cpp)
pybind11_add_module(cotrack_core MODULE ${COTRACK_CORE_SOURCES})
target_link_libraries(cotrack_core PRIVATE cotrack)
set_target_properties(cotrack_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/cotrack)
set(COTRACK_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "where cotrack._core is built")

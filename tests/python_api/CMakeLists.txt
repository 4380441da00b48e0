# The Python module (docs/python.md) with Debian's interpreter and the standard library's
# unittest: cotrack._core from this build, the cotrack executable to compare with.
set(COTRACK_PY_ENV
  "PYTHONPATH=${PROJECT_SOURCE_DIR}/python:${PROJECT_BINARY_DIR}/python"
  "COTRACK_CLI=$<TARGET_FILE:cotrack_cli>"
  "MPLBACKEND=Agg"
  "MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig"
  "OMP_NUM_THREADS=1")
foreach(suite IN ITEMS api cluster gil)
  if(suite STREQUAL "api")
    set(modules test_api test_plot)
  elseif(suite STREQUAL "cluster")
    set(modules test_cluster test_notebook)
  else()
    set(modules test_gil)
  endif()
  add_test(NAME python_${suite} COMMAND /usr/bin/python3 -m unittest -v ${modules}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${suite} PROPERTIES ENVIRONMENT "${COTRACK_PY_ENV}" TIMEOUT 900 LABELS python)
endforeach()
# How late Ctrl-C interrupts a run is bounded: nothing else of ctest runs meanwhile.
set_tests_properties(python_gil PROPERTIES RUN_SERIAL TRUE)

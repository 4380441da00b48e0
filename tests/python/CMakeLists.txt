# Figures of a run folder (python/cotrack/plot), checked with Debian's interpreter and
# the standard library's unittest.  With COTRACK_CLI the tests plot a real 5 s run made
# by the cotrack executable; without it they fall back to a NumPy fixture
# (tests/python/fixtures.py) — the verbose output says which.
add_test(NAME python_plot
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -v)
set_tests_properties(python_plot PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/python;COTRACK_CLI=$<TARGET_FILE:cotrack_cli>;MPLBACKEND=Agg;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig"
  TIMEOUT 900
  LABELS python)

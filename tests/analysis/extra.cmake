# Non-GoogleTest checks of the analysis layer (included from tests/CMakeLists.txt).
#
# The NumPy reference that test_analysis (ConstantsNumpy.*) calls on the paper scenario's
# C++ constants also checks itself against hand-derived closed forms (H = [a]); run that
# self-test on its own so a broken reference is told apart from a broken library.
add_test(NAME analysis_constants_numpy_selftest
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/analysis/constants_reference.py
                 --self-test)
set_tests_properties(analysis_constants_numpy_selftest PROPERTIES TIMEOUT 120)

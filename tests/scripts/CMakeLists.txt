# The repository's own checkers under scripts/, tested on small inline sources (pytest from
# Debian's python3-pytest, so Debian's python3, as the Python package's tests use).
set(TOCSIM_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "A Python with pytest for the scripts' tests")
add_test(NAME scripts.long_functions
         COMMAND ${TOCSIM_TEST_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_long_functions.py)
set_tests_properties(scripts.long_functions PROPERTIES
  ENVIRONMENT "TOCSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME scripts.module_graph
         COMMAND ${TOCSIM_TEST_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_module_graph.py)
set_tests_properties(scripts.module_graph PROPERTIES
  ENVIRONMENT "TOCSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

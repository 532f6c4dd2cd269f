# The Python package's tests (pytest from Debian's python3-pytest), one ctest per file so that
# ctest -j spreads them, against the package as built in <build>/python.
foreach(name api simulation env parallel_env render readme formation interrupt state trace_h5)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TOCSIM_EXE=$<TARGET_FILE:tocsim>;TOCSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

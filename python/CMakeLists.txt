# The Python package `tocsim`: the pybind11 module _tocsim over the C++ API (libtocsim) and the
# package's Python files, put together in <build>/python/tocsim/ so that PYTHONPATH=build/python
# imports it. Built for /usr/bin/python3 unless Python_EXECUTABLE says otherwise (the python3
# first on PATH may be another interpreter, without numpy).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE TOCSIM_NUMPY_MISSING OUTPUT_QUIET ERROR_QUIET)
if(TOCSIM_NUMPY_MISSING)
  message(FATAL_ERROR "${Python_EXECUTABLE} has no numpy (apt-get install python3-numpy, or "
                      "-DTOCSIM_BUILD_PYTHON=OFF)")
endif()

set(TOCSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/tocsim)
# NO_EXTRAS: no LTO (it would serialise the link and slow the default build)
pybind11_add_module(_tocsim NO_EXTRAS tocsim_module.cpp)
target_link_libraries(_tocsim PRIVATE tocsim_api)
set_target_properties(_tocsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TOCSIM_PYTHON_DIR})

# tocsim._render: the renderer's frames as numpy arrays, a module of its own so that the OSMesa
# stack stays out of libtocsim and of `import tocsim`
pybind11_add_module(_render NO_EXTRAS render_module.cpp)
target_link_libraries(_render PRIVATE tocsim_render tocsim_io)
set_target_properties(_render PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TOCSIM_PYTHON_DIR})

set(TOCSIM_PYTHON_SOURCES tocsim/__init__.py tocsim/env.py tocsim/parallel_env.py
                          tocsim/render.py)
foreach(file IN LISTS TOCSIM_PYTHON_SOURCES)
  configure_file(${file} ${PROJECT_BINARY_DIR}/python/${file} COPYONLY)
endforeach()

# installed: P/lib/python3/dist-packages/tocsim (Debian's place), finding libtocsim relative to it
set(TOCSIM_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH
    "Where the Python package is installed, relative to the prefix")
file(RELATIVE_PATH TOCSIM_PYTHON_TO_LIB /${TOCSIM_PYTHON_INSTALL_DIR}/tocsim /${CMAKE_INSTALL_LIBDIR})
# and the data (share/tocsim: models, worlds, examples) relative to it (tocsim/_paths.py)
file(RELATIVE_PATH TOCSIM_PYTHON_TO_SHARE /${TOCSIM_PYTHON_INSTALL_DIR}/tocsim
     /${CMAKE_INSTALL_DATADIR}/tocsim)
configure_file(tocsim/_paths.py.in ${PROJECT_BINARY_DIR}/python/tocsim/_paths.py @ONLY)
set_target_properties(_tocsim PROPERTIES INSTALL_RPATH "$ORIGIN/${TOCSIM_PYTHON_TO_LIB}")
install(TARGETS _tocsim _render LIBRARY DESTINATION ${TOCSIM_PYTHON_INSTALL_DIR}/tocsim)
install(FILES ${TOCSIM_PYTHON_SOURCES} ${PROJECT_BINARY_DIR}/python/tocsim/_paths.py
        DESTINATION ${TOCSIM_PYTHON_INSTALL_DIR}/tocsim)

# the .deb's module is built for this Python's ABI and imports numpy
math(EXPR TOCSIM_PYTHON_NEXT_MINOR "${Python_VERSION_MINOR} + 1")
set(TOCSIM_PYTHON_DEB_DEPENDS
    "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${TOCSIM_PYTHON_NEXT_MINOR}), python3-numpy"
    PARENT_SCOPE)

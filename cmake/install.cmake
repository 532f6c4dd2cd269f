# What `cmake --install build --prefix P` puts under P, and the Debian package of it
# (`cpack -G DEB` in the build folder):
#   bin/tocsim                             the program
#   LIBDIR/libtocsim.so*                   the C++ API (tocsim::tocsim)
#   include/tocsim/tocsim.h                the C++ API
#   include/tocsim/tocsim_plugin.h         the plugin ABI (tocsim::plugin_api)
#   LIBDIR/cmake/tocsim/                   tocsimConfig.cmake, its version file, the targets
#   LIBDIR/pkgconfig/tocsim.pc             pkg-config, prefix relative to the file
#   TOCSIM_PYTHON_INSTALL_DIR/tocsim/      the Python package (when built)
#   LIBDIR/tocsim/plugins/                 the example plugins (a bare `plugin:` name finds them)
#   share/tocsim/{models,worlds,examples}  the robots, the worlds, the examples to copy
#   share/doc/tocsim/                      copyright (Debian's format), LICENSE, CITATION.cff
include(CMakePackageConfigHelpers)

# data: a world's `robot: ../models/...` resolves inside share/tocsim as in the source tree
install(DIRECTORY models worlds DESTINATION ${CMAKE_INSTALL_DATADIR}/tocsim)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tocsim/examples
        PATTERN CMakeLists.txt EXCLUDE)
# each example plugin's CMakeLists.txt builds it alone against the installed package
foreach(plugin timeopt_local_c formation_timeopt_local)
  install(FILES examples/plugins/${plugin}/CMakeLists.txt
          DESTINATION ${CMAKE_INSTALL_DATADIR}/tocsim/examples/plugins/${plugin})
endforeach()
install(FILES cmake/debian/copyright LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(TARGETS tocsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS tocsim_api tocsim_plugin_api EXPORT tocsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/tocsim/tocsim.h src/control/tocsim_plugin.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tocsim)

set(TOCSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tocsim)
install(EXPORT tocsimTargets NAMESPACE tocsim:: DESTINATION ${TOCSIM_CMAKE_DIR})
configure_package_config_file(cmake/tocsimConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/tocsimConfig.cmake
                              INSTALL_DESTINATION ${TOCSIM_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_BINDIR)
# 0.x: a minor release may change the API
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/tocsimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/tocsimConfig.cmake
        ${PROJECT_BINARY_DIR}/cmake/tocsimConfigVersion.cmake DESTINATION ${TOCSIM_CMAKE_DIR})

# pkg-config: the prefix is found from the .pc file's own place, so the tree can move
file(RELATIVE_PATH TOCSIM_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" TOCSIM_PC_TO_PREFIX "${TOCSIM_PC_TO_PREFIX}")
configure_file(cmake/tocsim.pc.in ${PROJECT_BINARY_DIR}/cmake/tocsim.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cmake/tocsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# the Debian package: tocsim_<version>_amd64.deb, Depends from dpkg-shlibdeps
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tocsim)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "tocsim developers <tocsim@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Simulator of torque-limited diff-drive robots reaching velocity consensus")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
# added to what dpkg-shlibdeps finds: the programs tocsim runs (ffmpeg for --video and render,
# gnuplot for plot and every sweep's figures) and, with the module, its interpreter and numpy
# (python/CMakeLists.txt), and libOSMesa, which the renderer opens with dlopen at its first frame
# (so dpkg-shlibdeps does not see it)
set(TOCSIM_DEB_DEPENDS "ffmpeg, gnuplot-nox | gnuplot, libosmesa6 (>= 20.0)")
if(TOCSIM_PYTHON_DEB_DEPENDS)
  string(APPEND TOCSIM_DEB_DEPENDS ", ${TOCSIM_PYTHON_DEB_DEPENDS}")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${TOCSIM_DEB_DEPENDS}")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
include(CPack)

# The installed package, from the outside (scripts, since they drive cmake, cpack and dpkg).
add_test(NAME package.consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME package.deb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
add_test(NAME package.install
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package.consumer package.deb package.install PROPERTIES LABELS package
                     TIMEOUT 300)
add_test(NAME package.licence
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/licence_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})

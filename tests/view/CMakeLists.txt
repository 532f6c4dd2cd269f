# `tocsim view` tests (ctest label view, in the default suite: about two minutes on 2 cores). The
# pages are opened from file:// in Debian's chromium (headless, SwiftShader GL) through
# puppeteer-core from the viewer's npm packages; without node, npm or chromium they are reported
# skipped, with what to install.
# the page's data in C++: base64, sampling, the size estimate behind the budget
add_executable(view_test page_data_test.cpp)
target_link_libraries(view_test PRIVATE tocsim_view tocsim_io nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(view_test PRIVATE TOCSIM_BINARY="$<TARGET_FILE:tocsim>")
add_dependencies(view_test tocsim)
gtest_discover_tests(view_test PROPERTIES LABELS view)

find_program(TOCSIM_CHROMIUM NAMES chromium chromium-browser)
set(runs ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(cases run mesh formation anomaly compare sweep team)
if(NOT TOCSIM_VIEW_MODULES)
  set(skip "node and npm were not found when tocsim was configured (scripts/install-deps.sh)")
elseif(NOT TOCSIM_CHROMIUM)
  set(skip "chromium was not found (scripts/install-deps.sh --view installs it)")
endif()
if(skip)
  foreach(name setup bad_folders ${cases})
    add_test(NAME view.${name} COMMAND sh -c "echo 'skipped: ${skip}'; exit 77")
    set_tests_properties(view.${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS view)
  endforeach()
  return()
endif()
add_test(NAME view.setup COMMAND bash ${here}/make_runs.sh $<TARGET_FILE:tocsim> ${runs})
set_tests_properties(view.setup PROPERTIES FIXTURES_SETUP view_runs LABELS view TIMEOUT 300)
add_test(NAME view.bad_folders COMMAND bash ${here}/bad_folders.sh $<TARGET_FILE:tocsim> ${runs})
set_tests_properties(view.bad_folders PROPERTIES FIXTURES_REQUIRED view_runs LABELS view)
foreach(c ${cases})
  add_test(NAME view.${c}
           COMMAND ${TOCSIM_NODE} ${here}/view_test.cjs ${c} --modules ${TOCSIM_VIEW_MODULES}
                   --chromium ${TOCSIM_CHROMIUM} --runs ${runs})
  set_tests_properties(view.${c} PROPERTIES FIXTURES_REQUIRED view_runs LABELS view TIMEOUT 180)
endforeach()

# `tocsim view`: the page writer, and the viewer's JavaScript (web/) bundled at build time.
# node and npm (scripts/install-deps.sh) install the pinned packages of web/package-lock.json into
# the build tree with `npm ci`; esbuild bundles web/src into one script, which embed.mjs turns into
# a C++ array the binary carries. Without node or npm the viewer is left out: `tocsim view` says
# so and the browser tests (label view) report themselves skipped.
find_program(TOCSIM_NODE node)
find_program(TOCSIM_NPM npm)
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_build ${CMAKE_CURRENT_BINARY_DIR}/web)
if(TOCSIM_NODE AND TOCSIM_NPM)
  set(TOCSIM_VIEW_MODULES ${web_build}/node_modules CACHE INTERNAL "the viewer's npm packages")
  file(MAKE_DIRECTORY ${web_build})
  add_custom_command(
    OUTPUT ${web_build}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E copy ${web}/package.json ${web}/package-lock.json ${web_build}
    COMMAND ${TOCSIM_NPM} ci --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${web_build}
    DEPENDS ${web}/package.json ${web}/package-lock.json
    COMMENT "npm ci: the viewer's pinned packages (three, uplot, esbuild, puppeteer-core, pngjs)")
  file(GLOB web_sources CONFIGURE_DEPENDS ${web}/src/*.js ${web}/src/*.css)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bundle.js
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${web_build}/node_modules
            ${web_build}/node_modules/.bin/esbuild ${web}/src/main.js --bundle --minify
            --format=iife --loader:.css=text --log-level=warning
            --outfile=${CMAKE_CURRENT_BINARY_DIR}/bundle.js
    DEPENDS ${web_sources} ${web_build}/node_modules/.package-lock.json
    COMMENT "esbuild: the viewer's bundle")
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bundle.cpp
    COMMAND ${TOCSIM_NODE} ${web}/embed.mjs ${CMAKE_CURRENT_BINARY_DIR}/bundle.js
            ${CMAKE_CURRENT_BINARY_DIR}/bundle.cpp
    DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/bundle.js ${web}/embed.mjs
    COMMENT "embedding the viewer's bundle")
  set(bundle_source ${CMAKE_CURRENT_BINARY_DIR}/bundle.cpp)
else()
  message(WARNING "tocsim: node or npm not found: `tocsim view` is left out and its browser tests "
                  "are skipped (scripts/install-deps.sh installs them; then configure again)")
  set(TOCSIM_VIEW_MODULES "" CACHE INTERNAL "the viewer's npm packages")
  set(bundle_source bundle_missing.cpp)
endif()
add_library(tocsim_view view.cpp run_reader.cpp page_data.cpp sweep_data.cpp ${bundle_source})
target_link_libraries(tocsim_view PUBLIC tocsim_core PRIVATE tocsim_io nlohmann_json::nlohmann_json)

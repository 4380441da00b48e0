# `cotrack view` (docs/viewer.md): its HTTP server (include/cotrack/view, src/view; Boost.Beast,
# header-only, from the Boost already required) as a library of its own above io, so the core
# library holds no server; and the page it serves, built from web/ with Node and npm.

add_library(cotrack_view STATIC ${PROJECT_SOURCE_DIR}/src/view/http_server.cpp
                                ${PROJECT_SOURCE_DIR}/src/view/run_catalog.cpp)
# Above io, beside runtime; it uses no use case (use/) and no runtime.
target_link_libraries(cotrack_view PUBLIC cotrack_io Threads::Threads)
add_dependencies(cotrack_view cotrack_layer_check)

# ---- the web page ------------------------------------------------------------------------
# npm ci installs web/package-lock.json's packages (esbuild, uPlot, playwright-core) into
# web/node_modules (not committed); esbuild bundles web/src into ${COTRACK_WEB_OUT}
# (index.html, viewer.js, viewer.css), which `cotrack view` finds next to the executable.
# npm ci needs the registry once, at build time; nothing is fetched when the page runs.
# Without npm or the registry the page is skipped with one message, and so are its tests.
option(COTRACK_WEB "Build the viewer's web page (needs Node and npm; npm ci reaches the registry once)" ON)
set(COTRACK_WEB_SRC ${PROJECT_SOURCE_DIR}/web)
set(COTRACK_WEB_OUT ${PROJECT_BINARY_DIR}/web)
set(COTRACK_WEB_BUILT OFF)
if(COTRACK_WEB)
  find_program(COTRACK_NODE node)
  find_program(COTRACK_NPM npm)
  set(_web_skip "")
  if(NOT COTRACK_NODE OR NOT COTRACK_NPM)
    set(_web_skip "no node or npm on PATH (scripts/setup installs them)")
  elseif(NOT EXISTS ${COTRACK_WEB_SRC}/node_modules/.package-lock.json)
    # Not installed yet: is the registry reachable? (npm ci would otherwise fail the build.)
    execute_process(COMMAND ${COTRACK_NPM} ping --fetch-timeout=8000 --fetch-retries=0
                    WORKING_DIRECTORY ${COTRACK_WEB_SRC} RESULT_VARIABLE _ping OUTPUT_QUIET ERROR_QUIET
                    TIMEOUT 30)
    if(NOT _ping EQUAL 0)
      set(_web_skip "npm cannot reach its registry for npm ci")
    endif()
  endif()
  if(_web_skip)
    message(STATUS "cotrack: the viewer's web page is not built: ${_web_skip}; `cotrack view` and its browser tests are skipped")
  else()
    set(COTRACK_WEB_BUILT ON)
    set(_stamp ${COTRACK_WEB_SRC}/node_modules/.package-lock.json)
    add_custom_command(
      OUTPUT ${PROJECT_BINARY_DIR}/web-npm-ci.stamp
      COMMAND ${COTRACK_NPM} ci --no-audit --no-fund --loglevel=error
      COMMAND ${CMAKE_COMMAND} -E touch ${PROJECT_BINARY_DIR}/web-npm-ci.stamp
      DEPENDS ${COTRACK_WEB_SRC}/package.json ${COTRACK_WEB_SRC}/package-lock.json
      WORKING_DIRECTORY ${COTRACK_WEB_SRC}
      COMMENT "npm ci (web/)"
      VERBATIM)
    file(GLOB_RECURSE _web_inputs CONFIGURE_DEPENDS ${COTRACK_WEB_SRC}/src/*.js ${COTRACK_WEB_SRC}/src/*.css
         ${COTRACK_WEB_SRC}/index.html ${COTRACK_WEB_SRC}/build.mjs)
    add_custom_command(
      OUTPUT ${COTRACK_WEB_OUT}/index.html ${COTRACK_WEB_OUT}/viewer.js ${COTRACK_WEB_OUT}/viewer.css
      COMMAND ${COTRACK_NODE} ${COTRACK_WEB_SRC}/build.mjs ${COTRACK_WEB_OUT}
      DEPENDS ${PROJECT_BINARY_DIR}/web-npm-ci.stamp ${_web_inputs}
      WORKING_DIRECTORY ${COTRACK_WEB_SRC}
      COMMENT "esbuild: the viewer's page -> ${COTRACK_WEB_OUT}"
      VERBATIM)
    add_custom_target(cotrack_web ALL DEPENDS ${COTRACK_WEB_OUT}/index.html)
  endif()
endif()

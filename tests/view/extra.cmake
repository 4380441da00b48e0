# The viewer's page (cmake/view.cmake): its built files checked, and the page in headless
# Chromium (Debian's chromium, scripts/setup) driven by playwright-core. Skipped, with the
# page, when Node, npm or the registry were missing at configure time.
if(COTRACK_WEB_BUILT)
  add_test(NAME view.web_bundle COMMAND ${COTRACK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view/check_bundle.mjs ${COTRACK_WEB_OUT})
  find_program(COTRACK_CHROMIUM NAMES chromium chromium-browser)
  if(COTRACK_CHROMIUM)
    add_test(NAME view.browser
             COMMAND ${COTRACK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view/browser_test.mjs
                     --cli $<TARGET_FILE:cotrack_cli> --web-src ${COTRACK_WEB_SRC} --chromium ${COTRACK_CHROMIUM})
    set_tests_properties(view.browser PROPERTIES TIMEOUT 300)
    # Live mode against a lockstep sim-time launch (six processes and the server): alone, on a
    # loopback domain of its own (tests/live/check.sh claims it).
    add_test(NAME view.browser_live
             COMMAND ${PROJECT_SOURCE_DIR}/tests/live/check.sh browser ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/live $<TARGET_FILE:cotrack_cli> ${COTRACK_CHROMIUM})
    set_tests_properties(view.browser_live PROPERTIES TIMEOUT 400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                         LABELS "view;launch")
  else()
    message(STATUS "cotrack: no chromium (scripts/setup installs it): the viewer's browser test is skipped")
  endif()
endif()

# The dashboard in headless Chromium (playwright-core from npm) against ptzcovd and camsim.
find_program(PTZCOV_NODE node)
find_program(PTZCOV_NPM npm)
find_program(PTZCOV_CHROMIUM NAMES chromium chromium-browser)
if(PTZCOV_NODE AND PTZCOV_NPM AND PTZCOV_CHROMIUM)
  add_test(NAME web.dashboard
           COMMAND ${CMAKE_COMMAND} -E env PTZCOV_BIN=$<TARGET_FILE:ptzcov>
                   PTZCOVD_BIN=$<TARGET_FILE:ptzcovd>
                   PTZCOV_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   PTZCOV_CHROMIUM=${PTZCOV_CHROMIUM}
                   PTZCOV_TEST_OUTPUT=${CMAKE_BINARY_DIR}/test-output
                   ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
  set_tests_properties(web.dashboard PROPERTIES TIMEOUT 120 LABELS integration)
else()
  message(STATUS "web: node/npm or chromium missing, dashboard test skipped")
endif()

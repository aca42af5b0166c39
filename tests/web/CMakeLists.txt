# The dashboard in headless Chromium (playwright-core from npm) against ptzcovd and camsim.
find_program(PTZCOV_NODE node)
find_program(PTZCOV_NPM npm)
find_program(PTZCOV_CHROMIUM NAMES chromium chromium-browser)
if(PTZCOV_NODE AND PTZCOV_NPM AND PTZCOV_CHROMIUM)
  # web.dashboard: the loop, the controls and the density editor (config without tags);
  # web.dashboard_tags: the found tags, the scan and the snapshots (camsim's tags section).
  # The tags test waits for a full scan (about 20 s in a release build, longer under sanitizers).
  # web.dashboard_obstacles: adding, dragging and deleting a box (admin; an operator is refused).
  ptzcov_node_tests(web ENTRIES "dashboard:dashboard.test.mjs:120" "dashboard_tags:tags.test.mjs:180"
                             "dashboard_obstacles:obstacles.test.mjs:120"
                    ENV PTZCOV_CHROMIUM=${PTZCOV_CHROMIUM}
                        PTZCOV_TEST_OUTPUT=${CMAKE_BINARY_DIR}/test-output)
else()
  message(STATUS "web: node/npm or chromium missing, dashboard test skipped")
endif()

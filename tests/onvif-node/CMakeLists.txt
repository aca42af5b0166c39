# Interoperability: the widely used npm "onvif" client drives `ptzcov camsim` (Node 20).
find_program(PTZCOV_NODE node)
find_program(PTZCOV_NPM npm)
if(PTZCOV_NODE AND PTZCOV_NPM)
  add_test(NAME onvif-node.npm-onvif-drives-camsim
           COMMAND ${CMAKE_COMMAND} -E env PTZCOV_BIN=$<TARGET_FILE:ptzcov>
                   PTZCOV_SCENE=${PROJECT_SOURCE_DIR}/config/demo-scene.json
                   ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
  set_tests_properties(onvif-node.npm-onvif-drives-camsim PROPERTIES TIMEOUT 120 LABELS integration)
else()
  message(STATUS "onvif-node: node or npm missing, interop test skipped")
endif()

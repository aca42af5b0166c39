# ptzcov_node_tests: one CTest test per Node test file of a directory, each run through the
# directory's run.sh (which installs its locked npm tooling) with the binaries under test passed
# in the environment. ENTRIES are "name:file:timeout_s"; ENV adds VAR=VALUE pairs.
function(ptzcov_node_tests prefix)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "ENTRIES;ENV")
  foreach(entry ${arg_ENTRIES})
    string(REPLACE ":" ";" entry "${entry}")
    list(GET entry 0 name)
    list(GET entry 1 file)
    list(GET entry 2 timeout)
    add_test(NAME ${prefix}.${name}
             COMMAND ${CMAKE_COMMAND} -E env PTZCOV_BIN=$<TARGET_FILE:ptzcov>
                     PTZCOVD_BIN=$<TARGET_FILE:ptzcovd>
                     PTZCOV_SOURCE_DIR=${PROJECT_SOURCE_DIR} ${arg_ENV}
                     ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${file})
    set_tests_properties(${prefix}.${name} PROPERTIES TIMEOUT ${timeout} LABELS integration)
  endforeach()
endfunction()

# ptzcov_scenario: the spec's scenario and result JSON, parsed and validated into the core's types.
add_library(ptzcov_scenario src/scenario_json.cpp src/result_json.cpp)
target_include_directories(ptzcov_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ptzcov_scenario PUBLIC ptzcov_coverage ptzcov_fields nlohmann_json::nlohmann_json
                                      PRIVATE ptzcov_flags)

# ptzcov_fields: the one JSON reader every document the project parses goes through (scenario,
# daemon configuration, density, calibration, camsim scene, faults), and its one error type.
add_library(ptzcov_fields src/field_error.cpp src/reader.cpp)
target_include_directories(ptzcov_fields PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_fields PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                    PRIVATE ptzcov_flags)

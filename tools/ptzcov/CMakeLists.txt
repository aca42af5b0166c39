# ptzcov: the companion CLI (simulate, render, plan; probe and camsim from the drivers; detect
# from vision).

# The placement planner ptzcov plan runs, a library so that tests score subsets with it.
add_library(ptzcov_planner STATIC planner.cpp)
target_include_directories(ptzcov_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ptzcov_planner PUBLIC ptzcov_coverage ptzcov_scenario PRIVATE ptzcov_flags)

# ptzcov calibrate's fits and config splice, a library so that tests check them directly.
add_library(ptzcov_calibrate STATIC calibrate_fit.cpp)
target_include_directories(ptzcov_calibrate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ptzcov_calibrate PUBLIC ptzcov_camera ptzcov_vision nlohmann_json::nlohmann_json
                                       PRIVATE ptzcov_flags ptzcov_fields)

add_executable(ptzcov main.cpp guarded.cpp simulate.cpp plan.cpp probe.cpp camsim.cpp detect.cpp
                      calibrate.cpp token.cpp token_file.cpp)
target_link_libraries(ptzcov PRIVATE ptzcov_flags ptzcov_cli_args ptzcov_scenario ptzcov_planner ptzcov_render
                                     ptzcov_onvif ptzcov_vapix ptzcov_isapi ptzcov_camsim
                                     ptzcov_camera_model
                                     ptzcov_vision ptzcov_calibrate ptzcov_daemon ptzcov_fields ptzcov_soap)
install(TARGETS ptzcov RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

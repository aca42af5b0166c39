# ptzcov: the companion CLI (simulate, render; probe and camsim from the drivers; detect
# from vision).
add_executable(ptzcov main.cpp simulate.cpp probe.cpp camsim.cpp detect.cpp)
target_link_libraries(ptzcov PRIVATE ptzcov_flags ptzcov_cli_args ptzcov_scenario ptzcov_render
                                     ptzcov_onvif ptzcov_vapix ptzcov_isapi ptzcov_camsim
                                     ptzcov_camera_model
                                     ptzcov_vision)

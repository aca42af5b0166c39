# ptzcov_daemon: ptzcovd's service layer (persistence first; the loop and API follow).
add_library(ptzcov_daemon src/state_store.cpp)
target_include_directories(ptzcov_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_daemon PUBLIC nlohmann_json::nlohmann_json PRIVATE ptzcov_flags)

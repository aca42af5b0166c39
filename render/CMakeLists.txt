# ptzcov_render: pictures of a configuration (Fig. 4 style) with OpenCV, for the CLI and the API.
add_library(ptzcov_render src/render.cpp)
target_include_directories(ptzcov_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptzcov_render PUBLIC ptzcov_coverage PRIVATE ptzcov_flags ptzcov_codecs ${OpenCV_LIBS})
target_include_directories(ptzcov_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

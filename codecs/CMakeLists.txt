# ptzcov_codecs: OpenCV's image encoders behind one first use, for every library that encodes
# (render's PNGs, camsim's snapshots, vision's annotated JPEGs). Header only.
add_library(ptzcov_codecs INTERFACE)
target_include_directories(ptzcov_codecs INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(ptzcov_codecs SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ptzcov_codecs INTERFACE ${OpenCV_LIBS})

# vision tests: the detector against the recorded reference detections and the duckietown photos,
# decoding of bad snapshots (and of good JPEGs, against cv::imdecode's pixels), localisation on
# camsim renders, fusion, the tag book, the scan planner, annotated snapshots and the camera
# palette (against render's and the dashboard's); and `ptzcov detect`.
add_executable(vision_tests detector_test.cpp image_test.cpp fusion_test.cpp localise_test.cpp
                            tag_book_test.cpp scan_plan_test.cpp annotate_test.cpp palette_test.cpp)
target_link_libraries(vision_tests PRIVATE ptzcov_flags ptzcov_vision ptzcov_camsim ptzcov_render
                                           JPEG::JPEG GTest::gtest_main)
ptzcov_test_paths(vision_tests SOURCES detector_test.cpp image_test.cpp localise_test.cpp
                                   tag_book_test.cpp scan_plan_test.cpp annotate_test.cpp
                                   palette_test.cpp)
ptzcov_discover_tests(vision_tests)

add_executable(vision_cli_tests detect_cli_test.cpp)
target_link_libraries(vision_cli_tests PRIVATE ptzcov_flags ptzcov_test_support nlohmann_json::nlohmann_json
                                               Eigen3::Eigen GTest::gtest_main)
ptzcov_test_paths(vision_cli_tests PROGRAMS ptzcov SOURCES detect_cli_test.cpp)
ptzcov_discover_tests(vision_cli_tests INTEGRATION)

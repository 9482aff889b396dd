# Video tests (tests/video/*.cpp): reading footage (VideoReader). The clips are made at test time by the ffmpeg
# command-line tool (installed by scripts/setup.sh); without it the configuration fails rather than the tests skip.
find_program(SIMPLICIA_FFMPEG ffmpeg REQUIRED)
file(GLOB SIMPLICIA_VIDEO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(simplicia_video_tests ${SIMPLICIA_VIDEO_TEST_SOURCES})
target_link_libraries(simplicia_video_tests PRIVATE simplicia_export simplicia_video simplicia_core simplicia_warnings GTest::gtest_main)
target_include_directories(simplicia_video_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(simplicia_video_tests PRIVATE
    SIMPLICIA_FFMPEG="${SIMPLICIA_FFMPEG}"
    SIMPLICIA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(simplicia_video_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

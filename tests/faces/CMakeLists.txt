# Face tests (tests/faces/*.cpp): landmarks, features, alignment, exaggeration. They need dlib's model
# (libdlib-data, installed by scripts/setup.sh) and fail without it.
file(GLOB SIMPLICIA_FACES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(simplicia_faces_tests ${SIMPLICIA_FACES_TEST_SOURCES})
target_link_libraries(simplicia_faces_tests PRIVATE simplicia_faces simplicia_core simplicia_warnings GTest::gtest_main)
if(TARGET simplicia_face_commands)
    target_link_libraries(simplicia_faces_tests PRIVATE simplicia_face_commands)
    target_include_directories(simplicia_faces_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()
target_include_directories(simplicia_faces_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# One tracking test sends its footage through H.264 with the ffmpeg command-line tool, as tests/video does.
find_program(SIMPLICIA_FFMPEG ffmpeg REQUIRED)
target_compile_definitions(simplicia_faces_tests PRIVATE
    SIMPLICIA_FFMPEG="${SIMPLICIA_FFMPEG}"
    SIMPLICIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SIMPLICIA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(simplicia_faces_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

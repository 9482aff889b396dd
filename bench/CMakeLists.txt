find_package(benchmark CONFIG REQUIRED)

add_executable(simplicia_bench_core bench_core.cpp)
target_link_libraries(simplicia_bench_core PRIVATE simplicia_core simplicia_warnings benchmark::benchmark)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gl/CMakeLists.txt AND TARGET simplicia_gl)
    add_subdirectory(gl)
endif()

add_executable(simplicia_bench_perf bench_perf.cpp)
target_link_libraries(simplicia_bench_perf PRIVATE simplicia_core simplicia_warnings benchmark::benchmark)

add_executable(simplicia_bench_video_reader bench_video_reader.cpp)
target_link_libraries(simplicia_bench_video_reader PRIVATE simplicia_video simplicia_core simplicia_warnings)

if(TARGET simplicia_faces)
    add_executable(simplicia_bench_face_tracker bench_face_tracker.cpp)
    target_link_libraries(simplicia_bench_face_tracker PRIVATE simplicia_faces simplicia_video simplicia_core
        simplicia_warnings)
endif()
if(TARGET simplicia_faces)
    # The defaults' measurement renders the face tests' synthetic footage (tests/faces/tracking_footage.h).
    add_executable(simplicia_bench_tracker_defaults bench_tracker_defaults.cpp)
    target_link_libraries(simplicia_bench_tracker_defaults PRIVATE simplicia_faces simplicia_core simplicia_warnings)
    target_include_directories(simplicia_bench_tracker_defaults PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(simplicia_bench_tracker_defaults PRIVATE SIMPLICIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

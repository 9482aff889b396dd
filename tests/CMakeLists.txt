find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Core tests: every tests/core/*.cpp, no GL, no display.
file(GLOB SIMPLICIA_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(simplicia_core_tests ${SIMPLICIA_CORE_TEST_SOURCES})
target_link_libraries(simplicia_core_tests PRIVATE simplicia_core simplicia_warnings GTest::gtest_main
    nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
target_include_directories(simplicia_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(simplicia_core_tests PRIVATE
    SIMPLICIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SIMPLICIA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
gtest_discover_tests(simplicia_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# GL tests (tests/gl/*.cpp), when the GL renderer is built.
if(TARGET simplicia_gl)
    file(GLOB SIMPLICIA_GL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)
    if(SIMPLICIA_GL_TEST_SOURCES)
        add_executable(simplicia_gl_tests ${SIMPLICIA_GL_TEST_SOURCES})
        target_link_libraries(simplicia_gl_tests PRIVATE simplicia_gl simplicia_core simplicia_warnings GTest::gtest_main
            OpenImageIO::OpenImageIO)
        target_include_directories(simplicia_gl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
        target_compile_definitions(simplicia_gl_tests PRIVATE
            SIMPLICIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
            SIMPLICIA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
        # The GLFW window test needs an X server: it is registered only under Xvfb, where it cannot skip.
        find_program(SIMPLICIA_XVFB_RUN xvfb-run REQUIRED)
        gtest_discover_tests(simplicia_gl_tests TEST_FILTER "-GlWindow.*" DISCOVERY_TIMEOUT 60
            PROPERTIES TIMEOUT 600)
        if(SIMPLICIA_XVFB_RUN)
            add_test(NAME gl.window_under_xvfb
                COMMAND ${SIMPLICIA_XVFB_RUN} -a -s "-screen 0 1600x1000x24"
                        $<TARGET_FILE:simplicia_gl_tests> --gtest_filter=GlWindow.*)
            set_tests_properties(gl.window_under_xvfb PROPERTIES TIMEOUT 300 ENVIRONMENT "SIMPLICIA_REQUIRE_WINDOW=1")
        endif()
    endif()
endif()

# Face tests (tests/faces/), when simplicia_faces is built (dlib).
if(TARGET simplicia_faces)
    add_subdirectory(faces)
endif()

# Video tests (tests/video/): reading footage.
add_subdirectory(video)

# End-to-end tests of the `simplicia` executable (tests/cli/*.sh), run by ctest.
file(GLOB SIMPLICIA_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
foreach(script ${SIMPLICIA_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:simplicia> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-work/${name})
    set_tests_properties(cli.${name} PROPERTIES TIMEOUT 600)
endforeach()

# Release quality: the save-kill subject for tests/cli/test_kill.sh, and the fuzz targets' corpus
# replays.
add_subdirectory(kill)
add_subdirectory(fuzz)

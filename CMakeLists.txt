cmake_minimum_required(VERSION 3.25)
project(simplicia VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SIMPLICIA_WERROR "Treat warnings in Simplicia's own code as errors" OFF)
option(SIMPLICIA_BUILD_TESTS "Build the test suite" ON)
option(SIMPLICIA_BUILD_BENCH "Build the benchmarks" ON)

find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian 12's OpenImageIOConfig.cmake names /usr/include/opencv4 (absent unless OpenCV's headers are installed),
# so take OpenImageIO through pkg-config and give it the usual target name.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(OpenImageIO::OpenImageIO INTERFACE IMPORTED)
target_link_libraries(OpenImageIO::OpenImageIO INTERFACE PkgConfig::OIIO)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# Warnings apply to our targets only; third-party headers come in as SYSTEM.
add_library(simplicia_warnings INTERFACE)
target_compile_options(simplicia_warnings INTERFACE -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion)
if(SIMPLICIA_WERROR)
    target_compile_options(simplicia_warnings INTERFACE -Werror)
endif()

add_subdirectory(src/core)
if(EXISTS ${PROJECT_SOURCE_DIR}/src/render/CMakeLists.txt)
    add_subdirectory(src/render)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/src/video/CMakeLists.txt)
    add_subdirectory(src/video)
endif()
add_subdirectory(src/app)

if(SIMPLICIA_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(SIMPLICIA_BUILD_BENCH)
    add_subdirectory(bench)
endif()

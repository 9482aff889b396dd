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

# Sanitizers: -DSIMPLICIA_SANITIZE=address,undefined builds every target of this project (the only
# code compiled here is ours; system libraries come prebuilt) with those sanitizers. UBSan reports abort the
# process (-fno-sanitize-recover) so that a test with a report fails. scripts/test-sanitize.sh uses it.
set(SIMPLICIA_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list, e.g. address,undefined (empty: off)")
if(SIMPLICIA_SANITIZE)
    set(simplicia_sanitize_flags -fsanitize=${SIMPLICIA_SANITIZE} -fno-omit-frame-pointer)
    if(SIMPLICIA_SANITIZE MATCHES "undefined")
        list(APPEND simplicia_sanitize_flags -fno-sanitize-recover=undefined)
    endif()
    add_compile_options(${simplicia_sanitize_flags})
    add_link_options(-fsanitize=${SIMPLICIA_SANITIZE})
    message(STATUS "Simplicia: sanitizers ${SIMPLICIA_SANITIZE}")
endif()

add_subdirectory(src/core)
if(EXISTS ${PROJECT_SOURCE_DIR}/src/render/CMakeLists.txt)
    add_subdirectory(src/render)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/src/video/CMakeLists.txt)
    add_subdirectory(src/video)
endif()
add_subdirectory(src/export) # after render and video, before ui/: the editor's export uses it
if(EXISTS ${PROJECT_SOURCE_DIR}/src/faces/CMakeLists.txt)
    add_subdirectory(src/faces)
endif() # before ui/: the editor's Face section uses it
if(EXISTS ${PROJECT_SOURCE_DIR}/ui/CMakeLists.txt)
    add_subdirectory(ui)
endif()
add_subdirectory(src/app)

if(SIMPLICIA_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(SIMPLICIA_BUILD_BENCH)
    add_subdirectory(bench)
endif()

# Installation and the Debian package (docs/release.md). Shaders are embedded in the binary, so the
# binary, the examples, the desktop entry, its icon, the man page and the format's notes are all there is.
include(GNUInstallDirs)
install(TARGETS simplicia RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/simplicia/examples)
install(FILES packaging/simplicia.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES packaging/simplicia.png DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/256x256/apps)
install(FILES packaging/simplicia.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES README.md docs/project-format.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_PACKAGE_NAME simplicia)
set(CPACK_PACKAGE_VENDOR "The Simplicia developers")
set(CPACK_PACKAGE_CONTACT "The Simplicia developers <simplicia@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Extreme caricatures, animated caricatures and face morphs")
set(CPACK_PACKAGE_DESCRIPTION "Simplicia deforms photographs by simplicial deformation (points, lines and \
triangles placed on a face, blended translation fields on a texture-mapped grid) into caricatures, animated \
caricature sequences and face-to-face morphs, rendered to images, image sequences and videos.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
# Shared libraries come from dpkg-shlibdeps (dpkg-dev); Mesa's EGL vendor and DRI drivers are loaded with
# dlopen at run time, so dpkg-shlibdeps cannot see them: they are named here.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri")
include(CPack)

# simplicia_faces: face landmarks (dlib, run-time model from libdlib-data), features built from them, alignment
# and exaggeration from the mean face (docs/faces.md).
find_package(dlib CONFIG)
if(NOT dlib_FOUND)
    message(WARNING "dlib not found (Debian: libdlib-dev): building without `simplicia landmarks`, `exaggerate`, `morph`")
    return()
endif()
add_library(simplicia_faces STATIC landmarks.cpp face_features.cpp one_euro.cpp face_tracker.cpp)
target_include_directories(simplicia_faces PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(simplicia_faces PUBLIC simplicia_core PRIVATE simplicia_warnings dlib::dlib)
# dlib is an imported target, so its headers (/usr/include) come in as SYSTEM: our warnings do not apply to them.
# Its tests: tests/faces/CMakeLists.txt (added from tests/CMakeLists.txt).

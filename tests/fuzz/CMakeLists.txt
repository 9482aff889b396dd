# Fuzz targets (tests/fuzz/README.md). Built by every build: with a plain compiler each replays its seed corpus
# as a ctest test (fuzz.*), under the sanitizers too in build-asan; built with afl-g++ (tests/fuzz/run.sh,
# build-fuzz/) they are AFL++ persistent-mode targets.
foreach(target project field)
    add_executable(simplicia_fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(simplicia_fuzz_${target} PRIVATE simplicia_core simplicia_warnings)
    target_include_directories(simplicia_fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME fuzz.${target}_corpus
        COMMAND simplicia_fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz.${target}_corpus PROPERTIES TIMEOUT 300)
endforeach()

# Benchmarks of the GL renderer (simplicia_gl) on the headless EGL context; added by bench/CMakeLists.txt when
# simplicia_gl exists. Run: ./build/bench/gl/simplicia_bench_gl   (figures in bench/README.md)
find_package(benchmark CONFIG REQUIRED)
add_executable(simplicia_bench_gl bench_gl.cpp)
target_link_libraries(simplicia_bench_gl PRIVATE simplicia_gl simplicia_core simplicia_warnings benchmark::benchmark)
# The field-evaluation benchmark plays the repository's animated example.
target_compile_definitions(simplicia_bench_gl PRIVATE SIMPLICIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

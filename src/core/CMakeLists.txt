# simplicia_core: the math, the model and image I/O. No GL, no windowing.
add_library(simplicia_core STATIC
    weight_kernel.cpp
    simplex.cpp
    translation_field.cpp
    field_cache.cpp
    flow.cpp
    forward_grid.cpp
    adaptive_lattice.cpp
    raster.cpp
    file_io.cpp
    raster_kernel_baseline.cpp
    raster_kernel_avx2.cpp
    texture.cpp
    still.cpp
    image.cpp
    image_io.cpp
    image_signature.cpp
    point_keys.cpp
    project.cpp
    project_json.cpp
    project_diagnostics.cpp
    footage.cpp
    project_reader.cpp
    project_writer.cpp
    track.cpp
    frame.cpp
    warp_cache.cpp
    warp_point.cpp
    parallel.cpp
)
target_include_directories(simplicia_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(simplicia_core
    PUBLIC glm::glm Threads::Threads
    PRIVATE simplicia_warnings OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
# Inner loops (field cache, rasteriser) vectorise only when sqrt need not set errno and selects may be
# if-converted; neither changes a result: no errno is read and no floating-point trap is enabled.
target_compile_options(simplicia_core PRIVATE -fno-math-errno -fno-trapping-math)
# The rasteriser's inner loop is built a second time for AVX2 and chosen at run time (raster_kernel.h); no FMA, so
# both give the same sums.
set_source_files_properties(raster_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")

# simplicia_export: a project exported to a still, an image sequence or a video as one library call with a
# progress callback and cancellation (export.h), behind both `simplicia render` and the editor's export dialog.
# Renders with the GL renderer when one is built and a context can be had, else with the CPU twin.
add_library(simplicia_export STATIC export_plan.cpp export_run.cpp frame_renderer.cpp)
target_include_directories(simplicia_export PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(simplicia_export PUBLIC simplicia_video simplicia_core PRIVATE simplicia_warnings)
if(TARGET simplicia_gl)
    target_link_libraries(simplicia_export PRIVATE simplicia_gl)
    target_compile_definitions(simplicia_export PRIVATE SIMPLICIA_HAVE_GL=1)
endif()

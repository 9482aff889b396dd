add_executable(simplicia main.cpp cmd_info.cpp cmd_render.cpp)
target_link_libraries(simplicia PRIVATE simplicia_core simplicia_warnings CLI11::CLI11)
target_include_directories(simplicia PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Video export: progress display, and the FFmpeg encoders of simplicia_video.
target_sources(simplicia PRIVATE progress.cpp)
target_link_libraries(simplicia PRIVATE simplicia_export simplicia_video)
# The editor: `simplicia edit`, when simplicia_ui is built (ImGui, GLFW, the GL renderer).
if(TARGET simplicia_ui)
    target_sources(simplicia PRIVATE cmd_edit.cpp)
    target_link_libraries(simplicia PRIVATE simplicia_ui)
    target_compile_definitions(simplicia PRIVATE SIMPLICIA_HAVE_EDITOR=1)
endif()
# The GL renderer, the default of `render --backend auto` when a context can be had.
if(TARGET simplicia_gl)
    target_link_libraries(simplicia PRIVATE simplicia_gl)
    target_compile_definitions(simplicia PRIVATE SIMPLICIA_HAVE_GL=1)
endif()
# Faces: `simplicia landmarks`, `exaggerate`, `morph`, when simplicia_faces is built (dlib).
if(TARGET simplicia_faces)
    target_sources(simplicia PRIVATE cmd_landmarks.cpp cmd_landmarks_video.cpp cmd_exaggerate.cpp cmd_morph.cpp)
    target_link_libraries(simplicia PRIVATE simplicia_faces)
    target_compile_definitions(simplicia PRIVATE SIMPLICIA_HAVE_FACES=1)
endif()

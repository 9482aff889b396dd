# The editor (ARCHITECTURE.md §3: app -> ui -> render -> core).

# The command layer (model changes with undo/redo), the canvas view transform, recovery and the export job. No
# ImGui, and no GL of their own (the export job's library renders headless), so their tests need no display.
add_library(simplicia_commands STATIC document.cpp history.cpp feature_commands.cpp timeline_commands.cpp curves.cpp export_job.cpp recovery.cpp view.cpp)
target_include_directories(simplicia_commands PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(simplicia_commands PUBLIC simplicia_export simplicia_core Threads::Threads PRIVATE simplicia_warnings)

# The face commands (Detect face, Exaggerate), when simplicia_faces is built (dlib). Their tests are in tests/faces.
if(TARGET simplicia_faces)
    add_library(simplicia_face_commands STATIC face_commands.cpp)
    target_link_libraries(simplicia_face_commands PUBLIC simplicia_commands simplicia_faces PRIVATE simplicia_warnings)
endif()

if(SIMPLICIA_BUILD_TESTS)
    enable_testing() # the top level enables testing after this folder
    find_package(GTest CONFIG REQUIRED)
    include(GoogleTest)
    add_executable(simplicia_ui_tests ${PROJECT_SOURCE_DIR}/tests/ui/test_commands.cpp
        ${PROJECT_SOURCE_DIR}/tests/ui/test_view.cpp
        ${PROJECT_SOURCE_DIR}/tests/ui/test_timeline.cpp
        ${PROJECT_SOURCE_DIR}/tests/ui/test_recovery_export.cpp)
    target_link_libraries(simplicia_ui_tests PRIVATE simplicia_commands simplicia_core simplicia_warnings GTest::gtest_main)
    target_compile_definitions(simplicia_ui_tests PRIVATE SIMPLICIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(simplicia_ui_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# The Dear ImGui editor: needs the GL renderer with its GLFW window context, and Debian's libimgui-dev (1.86), whose
# GLFW and OpenGL 3 backends ship as sources.
if(NOT TARGET simplicia_gl_window)
    message(STATUS "simplicia_ui: the GL renderer with GLFW is not built; the editor is not built")
    return()
endif()
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
set(SIMPLICIA_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Folder holding imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp (Debian's libimgui-dev)")
find_package(glfw3 3.3 CONFIG QUIET)
if(NOT IMGUI_FOUND OR NOT glfw3_FOUND OR NOT EXISTS ${SIMPLICIA_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
   OR NOT EXISTS ${SIMPLICIA_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
    message(STATUS "simplicia_ui: Dear ImGui (libimgui-dev), its backends or GLFW not found; the editor is not built")
    return()
endif()

# The backends are third-party code: built without our warnings, their headers SYSTEM.
add_library(simplicia_imgui_backends STATIC
    ${SIMPLICIA_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
    ${SIMPLICIA_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(simplicia_imgui_backends SYSTEM PUBLIC /usr/include/imgui /usr/include/imgui/backends)
target_link_libraries(simplicia_imgui_backends PUBLIC PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})
# Debian's Dear ImGui 1.86 OpenGL 3 backend (third-party sources compiled into the editor above) has an
# off-by-one in its GL loader: imgui_impl_opengl3_loader.h fills `GL3WProcs::ptr[53]` from 54 proc_names, so UBSan
# reports "index 53 out of bounds" at every editor start. The write stays inside the union (its struct member has
# 54 pointers), so it is harmless, but the report would abort the editor. Its bounds checks are made recoverable
# here so that tests/sanitizer-suppressions/ubsan.supp can name that one header; any other UBSan report in these
# backends still stops the process (UBSAN_OPTIONS=halt_on_error=1 in scripts/test-sanitize.sh).
if(SIMPLICIA_SANITIZE MATCHES "undefined")
    target_compile_options(simplicia_imgui_backends PRIVATE -fsanitize-recover=bounds)
endif()

add_library(simplicia_ui STATIC
    editor.cpp
    editor_actions.cpp
    editor_menu.cpp
    editor_pictures.cpp
    editor_prompts.cpp
    editor_shortcuts.cpp
    test_log.cpp
    input_queue.cpp
    numeric_field.cpp
    file_browser.cpp
    panel_canvas.cpp
    canvas_input.cpp
    clipboard_x11.cpp
    panel_export.cpp
    panel_face.cpp
    panel_features.cpp
    panel_properties.cpp
    panel_status.cpp
    panel_timeline.cpp
    settings.cpp)
target_include_directories(simplicia_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(simplicia_ui
    PUBLIC simplicia_commands simplicia_gl simplicia_core
    PRIVATE simplicia_warnings simplicia_imgui_backends nlohmann_json::nlohmann_json)
# The clipboard's image offer talks X11 itself (GLFW 3.3's clipboard is text only).
find_package(X11)
if(X11_FOUND)
    target_link_libraries(simplicia_ui PRIVATE X11::X11)
    target_compile_definitions(simplicia_ui PRIVATE SIMPLICIA_HAVE_X11=1)
endif()
if(TARGET simplicia_face_commands)
    target_link_libraries(simplicia_ui PRIVATE simplicia_face_commands)
    target_compile_definitions(simplicia_ui PRIVATE SIMPLICIA_HAVE_FACES=1)
endif()

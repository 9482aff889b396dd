# simplicia_gl: the OpenGL 3.3 core renderer (ARCHITECTURE.md §3). The only library that includes GL headers.
find_package(OpenGL COMPONENTS OpenGL EGL)
if(NOT OpenGL_OpenGL_FOUND OR NOT OpenGL_EGL_FOUND)
    message(STATUS "simplicia_gl: OpenGL (GLVND libOpenGL) or EGL not found; the GL renderer is not built")
    return()
endif()

# Shaders: every shaders/*.vert and *.frag becomes a string literal in a generated .inc (embed_shaders.cmake).
file(GLOB SIMPLICIA_SHADER_FILES CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag)
list(SORT SIMPLICIA_SHADER_FILES)
string(REPLACE ";" "|" SIMPLICIA_SHADER_ARG "${SIMPLICIA_SHADER_FILES}")
set(SIMPLICIA_SHADER_INC ${CMAKE_CURRENT_BINARY_DIR}/generated/shader_sources.inc)
add_custom_command(
    OUTPUT ${SIMPLICIA_SHADER_INC}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SIMPLICIA_SHADER_INC} -DSHADERS=${SIMPLICIA_SHADER_ARG}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
    DEPENDS ${SIMPLICIA_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
    COMMENT "Embedding shaders/ into simplicia_gl"
    VERBATIM)

add_library(simplicia_gl STATIC
    gl_check.cpp
    gl_objects.cpp
    shader_library.cpp
    headless_context.cpp
    gl_renderer.cpp
    gl_renderer_resources.cpp
    field_shader.cpp
    display.cpp
    ${SIMPLICIA_SHADER_INC}
)
target_include_directories(simplicia_gl PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(simplicia_gl
    PUBLIC simplicia_core
    PRIVATE simplicia_warnings OpenGL::OpenGL OpenGL::EGL)
target_compile_definitions(simplicia_gl PRIVATE GL_GLEXT_PROTOTYPES)
# SIMPLICIA_GL_CHECK is on in Debug by NDEBUG; this turns it on in every build type.
option(SIMPLICIA_GL_CHECKS "Check glGetError after GL calls in all build types" OFF)
if(SIMPLICIA_GL_CHECKS)
    target_compile_definitions(simplicia_gl PRIVATE SIMPLICIA_GL_CHECKS=1)
endif()

# The GLFW window context (window_context.h) is part of simplicia_gl when GLFW 3.3 is there; libglfw is only
# initialised when a window is asked for, so `render` still needs no display. simplicia_gl_window names it for the
# editor.
find_package(glfw3 3.3 CONFIG QUIET)
if(glfw3_FOUND)
    target_sources(simplicia_gl PRIVATE window_context.cpp)
    target_link_libraries(simplicia_gl PRIVATE glfw)
    target_compile_definitions(simplicia_gl PUBLIC SIMPLICIA_HAVE_GLFW=1)
    add_library(simplicia_gl_window ALIAS simplicia_gl)
else()
    message(STATUS "simplicia_gl: GLFW 3.3 not found; the window context is not built")
endif()

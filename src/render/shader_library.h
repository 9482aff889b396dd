#pragma once
// The GLSL 330 core shaders of shaders/, embedded into the binary at build time (embed_shaders.cmake), and the
// programs the renderer links from them.
#include "core/expected.h"
#include "render/gl_objects.h"

#include <span>
#include <string_view>

namespace simplicia::gl {

/// One embedded file: its name in shaders/ ("grid.vert") and its text.
struct ShaderSource {
    std::string_view name;
    std::string_view text;
};

/// A program: a vertex and a fragment shader, by file name.
struct ProgramSource {
    std::string_view name;
    std::string_view vertex;
    std::string_view fragment;
};

/// Every file of shaders/, in name order.
std::span<const ShaderSource> shaderSources();
/// Every program the renderer uses.
std::span<const ProgramSource> programSources();

/// GL_VERTEX_SHADER for *.vert, GL_FRAGMENT_SHADER for *.frag, 0 otherwise.
unsigned shaderStage(std::string_view fileName);

/// Compiles one embedded file (needs a current context).
Expected<Shader> compileShader(std::string_view fileName);
/// Compiles and links one program of programSources() by name (needs a current context).
Expected<Program> buildProgram(std::string_view programName);

} // namespace simplicia::gl

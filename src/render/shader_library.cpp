#include "render/shader_library.h"

#include "render/gl.h"

#include <algorithm>
#include <string>

namespace simplicia::gl {

namespace {

constexpr ShaderSource kShaders[] = {
#include "shader_sources.inc"
};

constexpr ProgramSource kPrograms[] = {
    {"grid", "grid.vert", "grid.frag"},
    {"grid_field", "grid_field.vert", "grid.frag"},
    {"accumulate", "fullscreen.vert", "accumulate.frag"},
    {"solid", "fullscreen.vert", "solid.frag"},
};

const ShaderSource* findShader(std::string_view name)
{
    for (const ShaderSource& s : kShaders) {
        if (s.name == name) {
            return &s;
        }
    }
    return nullptr;
}

} // namespace

std::span<const ShaderSource> shaderSources()
{
    return kShaders;
}

std::span<const ProgramSource> programSources()
{
    return kPrograms;
}

unsigned shaderStage(std::string_view fileName)
{
    if (fileName.ends_with(".vert")) {
        return GL_VERTEX_SHADER;
    }
    if (fileName.ends_with(".frag")) {
        return GL_FRAGMENT_SHADER;
    }
    return 0;
}

Expected<Shader> compileShader(std::string_view fileName)
{
    const ShaderSource* source = findShader(fileName);
    if (source == nullptr) {
        return fail("shader " + std::string(fileName) + " is not embedded (is it in shaders/?)");
    }
    const unsigned stage = shaderStage(fileName);
    if (stage == 0) {
        return fail("shader " + std::string(fileName) + ": unknown stage (expected .vert or .frag)");
    }
    return Shader::compile(fileName, stage, source->text);
}

Expected<Program> buildProgram(std::string_view programName)
{
    const auto* it = std::find_if(std::begin(kPrograms), std::end(kPrograms),
                                  [&](const ProgramSource& p) { return p.name == programName; });
    if (it == std::end(kPrograms)) {
        return fail("no program named " + std::string(programName));
    }
    Expected<Shader> vertex = compileShader(it->vertex);
    if (!vertex) {
        return std::unexpected(vertex.error());
    }
    Expected<Shader> fragment = compileShader(it->fragment);
    if (!fragment) {
        return std::unexpected(fragment.error());
    }
    return Program::link(it->name, *vertex, *fragment);
}

} // namespace simplicia::gl

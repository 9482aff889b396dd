// The GL foundation: headless context, RAII objects, error checks, and every embedded shader.
#include "gl_test_util.h"
#include "render/gl.h"
#include "render/gl_objects.h"
#include "render/headless_context.h"
#include "render/shader_library.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>

using namespace simplicia;

static_assert(!std::is_copy_constructible_v<gl::Texture> && !std::is_copy_assignable_v<gl::Texture>);
static_assert(std::is_nothrow_move_constructible_v<gl::Texture> && std::is_nothrow_move_assignable_v<gl::Texture>);
static_assert(!std::is_copy_constructible_v<gl::Buffer> && std::is_nothrow_move_constructible_v<gl::Buffer>);
static_assert(!std::is_copy_constructible_v<gl::VertexArray> && std::is_nothrow_move_constructible_v<gl::VertexArray>);
static_assert(!std::is_copy_constructible_v<gl::Program> && std::is_nothrow_move_constructible_v<gl::Program>);
static_assert(!std::is_copy_constructible_v<gl::Framebuffer> && std::is_nothrow_move_constructible_v<gl::Framebuffer>);
static_assert(!std::is_copy_constructible_v<HeadlessContext> && std::is_nothrow_move_constructible_v<HeadlessContext>);

namespace {

// Each test here works in its own context, made current by the fixture; the shared renderer makes its own
// current again when it draws.
class GlObjects : public ::testing::Test {
protected:
    void SetUp() override
    {
        SIMPLICIA_REQUIRE_GL();
        auto ctx = HeadlessContext::create();
        ASSERT_TRUE(ctx) << ctx.error().message;
        m_context.emplace(std::move(*ctx));
        ASSERT_TRUE(m_context->makeCurrent());
    }

    std::optional<HeadlessContext> m_context;
};

std::string g_lastError;
void recordError(const std::string& message)
{
    g_lastError = message;
}

} // namespace

TEST_F(GlObjects, ContextIsCoreProfile33OrNewer)
{
    GLint major = 0;
    GLint minor = 0;
    GLint profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_TRUE(major > 3 || (major == 3 && minor >= 3)) << major << "." << minor;
    EXPECT_NE(profile & GL_CONTEXT_CORE_PROFILE_BIT, 0);
    EXPECT_TRUE(m_context->isCurrent());
    std::printf("[ context  ] %s\n", m_context->description().c_str());
}

TEST_F(GlObjects, ChecksAreOnInTests)
{
    EXPECT_TRUE(gl::checksEnabled());
}

TEST_F(GlObjects, MoveEmptiesTheSourceAndDestructorReleases)
{
    GLuint id = 0;
    {
        gl::Texture a(GL_TEXTURE_2D);
        id = a.id();
        ASSERT_NE(id, 0u);
        a.bind(0); // a name becomes a texture object on first bind
        EXPECT_EQ(glIsTexture(id), GL_TRUE);
        gl::Texture b(std::move(a));
        EXPECT_EQ(a.id(), 0u); // NOLINT(bugprone-use-after-move): the moved-from state is the contract
        EXPECT_FALSE(a);
        EXPECT_EQ(b.id(), id);
        EXPECT_EQ(b.target(), static_cast<unsigned>(GL_TEXTURE_2D));
        gl::Texture c(GL_TEXTURE_2D);
        const GLuint cid = c.id();
        c.bind(0);
        c = std::move(b); // releases c's own texture
        EXPECT_EQ(glIsTexture(cid), GL_FALSE);
        EXPECT_EQ(c.id(), id);
        EXPECT_EQ(b.id(), 0u); // NOLINT(bugprone-use-after-move)
    }
    EXPECT_EQ(glIsTexture(id), GL_FALSE);

    GLuint bufferId = 0;
    {
        gl::Buffer buffer(GL_ARRAY_BUFFER);
        const float data[4] = {1, 2, 3, 4};
        buffer.upload(data, sizeof data, GL_STATIC_DRAW);
        EXPECT_EQ(buffer.size(), sizeof data);
        bufferId = buffer.id();
        EXPECT_EQ(glIsBuffer(bufferId), GL_TRUE);
        gl::Buffer moved(std::move(buffer));
        EXPECT_EQ(buffer.id(), 0u); // NOLINT(bugprone-use-after-move)
    }
    EXPECT_EQ(glIsBuffer(bufferId), GL_FALSE);

    GLuint vaoId = 0;
    GLuint fboId = 0;
    {
        gl::VertexArray vao;
        vao.bind();
        vaoId = vao.id();
        gl::Framebuffer fbo;
        fbo.bind();
        fboId = fbo.id();
        EXPECT_EQ(glIsVertexArray(vaoId), GL_TRUE);
        EXPECT_EQ(glIsFramebuffer(fboId), GL_TRUE);
        glBindVertexArray(0);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    EXPECT_EQ(glIsVertexArray(vaoId), GL_FALSE);
    EXPECT_EQ(glIsFramebuffer(fboId), GL_FALSE);
}

TEST_F(GlObjects, FramebufferWithFloatTextureIsComplete)
{
    gl::Texture texture(GL_TEXTURE_2D);
    texture.bind(0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 16, 8, 0, GL_RGBA, GL_FLOAT, nullptr);
    gl::Framebuffer fbo;
    fbo.attachColor(texture);
    auto ok = fbo.checkComplete("test");
    EXPECT_TRUE(ok) << ok.error().message;
    gl::Framebuffer empty;
    auto incomplete = empty.checkComplete("empty");
    ASSERT_FALSE(incomplete);
    EXPECT_NE(incomplete.error().message.find("MISSING_ATTACHMENT"), std::string::npos) << incomplete.error().message;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

TEST_F(GlObjects, CheckReportsTheCallAndLocation)
{
    const gl::ErrorHandler previous = gl::setErrorHandler(&recordError);
    g_lastError.clear();
    SIMPLICIA_GL_CHECK(glBindTexture(GL_TEXTURE_2D, 0xdeadbeefu)); // not a name from glGenTextures
    gl::setErrorHandler(previous);
    EXPECT_NE(g_lastError.find("GL_INVALID_OPERATION"), std::string::npos) << g_lastError;
    EXPECT_NE(g_lastError.find("glBindTexture"), std::string::npos) << g_lastError;
    EXPECT_NE(g_lastError.find("test_gl_objects.cpp"), std::string::npos) << g_lastError;
}

TEST_F(GlObjects, EveryShaderCompilesAndEveryProgramLinks)
{
    ASSERT_FALSE(gl::shaderSources().empty());
    std::set<std::string> used;
    for (const gl::ProgramSource& p : gl::programSources()) {
        used.insert(std::string(p.vertex));
        used.insert(std::string(p.fragment));
        auto program = gl::buildProgram(p.name);
        EXPECT_TRUE(program) << program.error().message;
    }
    for (const gl::ShaderSource& s : gl::shaderSources()) {
        EXPECT_TRUE(s.text.starts_with("#version 330 core")) << s.name;
        auto shader = gl::compileShader(s.name);
        EXPECT_TRUE(shader) << shader.error().message;
        EXPECT_TRUE(used.contains(std::string(s.name))) << s.name << " is embedded but no program uses it";
    }
}

TEST_F(GlObjects, BrokenShaderGivesTheCompilerLog)
{
    auto shader = gl::Shader::compile("broken.frag", GL_FRAGMENT_SHADER,
                                      "#version 330 core\nout vec4 c;\nvoid main() { c = undefinedThing; }\n");
    ASSERT_FALSE(shader);
    EXPECT_NE(shader.error().message.find("broken.frag"), std::string::npos);
    EXPECT_NE(shader.error().message.find("undefinedThing"), std::string::npos) << shader.error().message;
}

TEST(GlContext, TwoHeadlessContextsLiveSideBySide)
{
    SIMPLICIA_REQUIRE_GL();
    auto a = HeadlessContext::create();
    ASSERT_TRUE(a) << a.error().message;
    auto b = HeadlessContext::create();
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_TRUE(b->isCurrent());
    HeadlessContext moved(std::move(*a));
    EXPECT_TRUE(moved.makeCurrent());
    EXPECT_TRUE(moved.isCurrent());
    EXPECT_FALSE(a->makeCurrent()); // NOLINT(bugprone-use-after-move): empty after the move
    *b = HeadlessContext(std::move(moved));
    EXPECT_TRUE(b->makeCurrent());
}

TEST(GlContext, DevicePlatformFallbackGivesAContext)
{
    SIMPLICIA_REQUIRE_GL();
    ::setenv("SIMPLICIA_EGL_PLATFORM", "device", 1);
    auto ctx = HeadlessContext::create();
    ::unsetenv("SIMPLICIA_EGL_PLATFORM");
    ASSERT_TRUE(ctx) << ctx.error().message;
    EXPECT_NE(ctx->description().find("EGL device"), std::string::npos) << ctx->description();
    std::printf("[ context  ] fallback: %s\n", ctx->description().c_str());
}

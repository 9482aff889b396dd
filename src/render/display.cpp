#include "render/display.h"

#include "render/gl.h"
#include "render/gl_check.h"

namespace simplicia::display {

void bindDefaultFramebuffer(int width, int height, float r, float g, float b)
{
    SIMPLICIA_GL_CHECK(glBindFramebuffer(GL_FRAMEBUFFER, 0));
    SIMPLICIA_GL_CHECK(glViewport(0, 0, width, height));
    SIMPLICIA_GL_CHECK(glClearColor(r, g, b, 1.0f));
    SIMPLICIA_GL_CHECK(glClear(GL_COLOR_BUFFER_BIT));
}

void finish()
{
    SIMPLICIA_GL_CHECK(glFinish());
}

void beginOpaqueImage()
{
    SIMPLICIA_GL_CHECK(glDisable(GL_BLEND));
}

} // namespace simplicia::display

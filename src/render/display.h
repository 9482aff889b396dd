#pragma once
// What a window that shows the renderer's pictures needs of GL beyond GlRenderer (the editor's frame around
// Dear ImGui): the default framebuffer bound and cleared, a wait for the GL, and an opaque picture drawn without
// blending. Each acts on the context current on the calling thread. This header does not include GL, so that
// nothing outside src/render makes a GL call.
namespace simplicia::display {

/// Binds the default framebuffer for drawing (GlRenderer::draw leaves its own bound), sets the viewport to
/// width x height pixels and clears the colour buffer to the opaque colour (r, g, b).
void bindDefaultFramebuffer(int width, int height, float r, float g, float b);

/// Returns once every GL command issued so far has been executed (glFinish): to time what was drawn.
void finish();

/// The draws that follow write their pixels as they are, without blending, until the caller's draw code sets its
/// own state again (Dear ImGui's backend does at ImDrawCallback_ResetRenderState). For an opaque picture, where
/// blending changes nothing but costs every pixel on a software rasteriser.
void beginOpaqueImage();

} // namespace simplicia::display

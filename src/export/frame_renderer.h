#pragma once
// The renderer behind every export (`simplicia render`, the editor): the GL one when a context can be had, or the CPU
// twin.
#include "core/expected.h"
#include "core/frame.h"

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace simplicia {

class FrameRenderer {
public:
    virtual ~FrameRenderer() = default;
    /// Premultiplied RGBA, canvas-sized, rows top-down, composited over the project's background.
    virtual Image render(const Project& project, const ProjectImages& images, double t, FrameStats* stats) = 0;
    /// The same frame as opaque 8-bit RGBA into `out` (canvas width * height * 4 bytes), byte for byte as
    /// video::toRgba8(render(...), false, ...) gives it; the CPU renderer draws a single image straight into it.
    virtual void renderRgba8(const Project& project, const ProjectImages& images, double t, FrameStats* stats,
                             std::span<std::uint8_t> out);
    virtual const char* name() const = 0;
    /// name() and, for `auto`, why: e.g. "cpu (auto: llvmpipe (LLVM 15.0.6, 256 bits), 4.5 ... is a software OpenGL)".
    virtual std::string describe() const { return name(); }
};

/// backend: "cpu", "gl" or "auto". `auto` takes GL on a hardware GPU; the CPU twin on a software OpenGL (llvmpipe,
/// softpipe, swrast: GL_RENDERER says which), which draws on the same cores and is the slower there; and the CPU twin
/// when no context can be had, with a one-line notice on stderr (unless quiet). `gl` without a context is an error. floatOutput asks the GL for float
/// framebuffers (for EXR and 16-bit TIFF output); 8-bit ones are about twice as fast on llvmpipe. clip: the
/// renderer will draw many frames of one clip, so each image's grid is built once for the whole clip.
Expected<std::unique_ptr<FrameRenderer>> makeFrameRenderer(const std::string& backend, bool quiet,
                                                           bool floatOutput = false, bool clip = false);

} // namespace simplicia

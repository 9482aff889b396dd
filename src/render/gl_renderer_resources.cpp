#include "render/gl_renderer_impl.h"

#include "render/gl_check.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace simplicia {

namespace {

GLenum internalFormat(FramebufferFormat f)
{
    switch (f) {
    case FramebufferFormat::Rgba16F:
        return GL_RGBA16F;
    case FramebufferFormat::Rgba32F:
        return GL_RGBA32F;
    case FramebufferFormat::Rgba8:
        break;
    }
    return GL_RGBA8;
}

} // namespace

GlRenderer::Impl::ImageKey GlRenderer::Impl::keyOf(const Image& image, std::int64_t frame)
{
    ImageKey key{image.rgba.data(), image.width, image.height, 1469598103934665603ull, frame};
    const std::size_t n = image.rgba.size();
    const std::size_t step = std::max<std::size_t>(1, n / 262144) | 1; // odd, so it visits every channel
    for (std::size_t i = 0; i < n; i += step) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &image.rgba[i], sizeof bits);
        key.fingerprint = (key.fingerprint ^ bits) * 1099511628211ull;
    }
    return key;
}

int GlRenderer::Impl::samplesFor(const GlOptions& wanted, int driverMax)
{
    const int samplesWanted = std::min(wanted.msaaSamples, driverMax);
    return samplesWanted >= 2 ? samplesWanted : 0;
}

Expected<void> GlRenderer::Impl::ensureTargets(int w, int h)
{
    const int wantSamples = samplesFor(options, maxSamples);
    if (canvas && w == width && h == height && wantSamples == samples && options.format == format) {
        return {};
    }
    if (w <= 0 || h <= 0) {
        return fail("canvas " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
    }
    const int limitW = std::min(maxTextureSize, maxViewport[0]);
    const int limitH = std::min(maxTextureSize, maxViewport[1]);
    if (w > limitW || h > limitH) {
        return fail("canvas " + std::to_string(w) + "x" + std::to_string(h) + " is larger than this OpenGL allows (" +
                    std::to_string(limitW) + "x" + std::to_string(limitH) + "); use --backend cpu");
    }
    auto makeTarget = [&](int sampleCount, const char* what) -> Expected<Target> {
        Target target{gl::Texture(sampleCount > 0 ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D), gl::Framebuffer()};
        target.texture.bind(0);
        if (sampleCount > 0) {
            SIMPLICIA_GL_CHECK(glTexImage2DMultisample(GL_TEXTURE_2D_MULTISAMPLE, sampleCount,
                                                       internalFormat(options.format), w, h, GL_TRUE));
        } else {
            SIMPLICIA_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat(options.format)), w, h,
                                            0, GL_RGBA, GL_FLOAT, nullptr));
            SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST));
            SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST));
            SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE));
            SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE));
            SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0));
        }
        target.fbo.attachColor(target.texture);
        if (Expected<void> ok = target.fbo.checkComplete(what); !ok) {
            return std::unexpected(ok.error());
        }
        return target;
    };
    layerMsaa.reset();
    layer.reset();
    canvas.reset();
    cpuLayer.reset();
    if (wantSamples > 0) {
        Expected<Target> t = makeTarget(wantSamples, "multisampled layer");
        if (!t) {
            return std::unexpected(t.error());
        }
        layerMsaa.emplace(std::move(*t));
    }
    for (auto [slot, what] : {std::pair{&layer, "layer"}, std::pair{&canvas, "canvas"}}) {
        Expected<Target> t = makeTarget(0, what);
        if (!t) {
            return std::unexpected(t.error());
        }
        slot->emplace(std::move(*t));
    }
    width = w;
    height = h;
    samples = wantSamples;
    format = options.format;
    return {};
}

Expected<const GlRenderer::Impl::CachedTexture*> GlRenderer::Impl::imageTexture(int index, const Image& image,
                                                                                std::int64_t frame)
{
    if (image.empty()) {
        return fail("image " + std::to_string(index) + " is empty");
    }
    if (image.width > maxTextureSize || image.height > maxTextureSize) {
        return fail("image " + std::to_string(index) + " (" + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + ") is larger than GL_MAX_TEXTURE_SIZE " +
                    std::to_string(maxTextureSize) + "; use --backend cpu");
    }
    if (textures.size() <= static_cast<std::size_t>(index)) {
        textures.resize(static_cast<std::size_t>(index) + 1);
    }
    std::optional<CachedTexture>& slot = textures[static_cast<std::size_t>(index)];
    const ImageKey key = keyOf(image, frame);
    if (!slot || !(slot->key == key)) {
        slot.emplace();
        slot->key = key;
        slot->width = image.width;
        slot->height = image.height;
        slot->texture.bind(0);
        SIMPLICIA_GL_CHECK(glPixelStorei(GL_UNPACK_ALIGNMENT, 4));
        SIMPLICIA_GL_CHECK(glPixelStorei(GL_UNPACK_ROW_LENGTH, 0));
        // Rows go up top-down as core holds them: texel row j is image row j, so v = y / height needs no flip.
        SIMPLICIA_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width, image.height, 0, GL_RGBA, GL_FLOAT,
                                        image.rgba.data()));
        SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE));
        SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE));
        SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR));
    }
    slot->texture.bind(0);
    const bool mip = options.mipmaps;
    if (mip && !slot->hasMipmaps) {
        // The CPU renderer's own levels (core's MipTexture), not glGenerateMipmap's: both backends then filter the
        // same texels. Level 0 is the image as uploaded above.
        const MipTexture levels(image);
        std::vector<float> data;
        for (int l = 1; l < levels.levelCount(); ++l) {
            const MipLevel& level = levels.level(l);
            data.resize(static_cast<std::size_t>(level.width) * static_cast<std::size_t>(level.height) * 4);
            levels.copyLevel(l, data.data());
            SIMPLICIA_GL_CHECK(glTexImage2D(GL_TEXTURE_2D, l, GL_RGBA32F, level.width, level.height, 0, GL_RGBA,
                                            GL_FLOAT, data.data()));
        }
        slot->levels = levels.levelCount();
        slot->hasMipmaps = true;
    }
    SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, mip ? slot->levels - 1 : 0));
    // grid.frag picks the levels itself (textureLod at integer levels) and blends them.
    SIMPLICIA_GL_CHECK(
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, mip ? GL_LINEAR_MIPMAP_NEAREST : GL_LINEAR));
    return &*slot;
}

void GlRenderer::Impl::uploadMesh(LayerMesh& mesh, const ForwardGrid& grid, std::span<const Vec2> positions, int imageW,
                                  int imageH, std::uint64_t restGeneration)
{
    mesh.vao.bind();
    auto toFloats = [&] {
        positionData.resize(positions.size() * 2);
        for (std::size_t i = 0; i < positions.size(); ++i) {
            positionData[2 * i] = static_cast<float>(positions[i].x);
            positionData[2 * i + 1] = static_cast<float>(positions[i].y);
        }
    };
    mesh.vertexCount = positions.size();
    if (restGeneration == 0) {
        toFloats();
        mesh.positions.upload(positionData.data(), positionData.size() * sizeof(float), GL_STREAM_DRAW);
    } else {
        if (restGeneration != mesh.restGeneration) {
            toFloats();
            mesh.fieldVao.bind();
            mesh.restPositions.upload(positionData.data(), positionData.size() * sizeof(float), GL_STATIC_DRAW);
            SIMPLICIA_GL_CHECK(glEnableVertexAttribArray(0));
            SIMPLICIA_GL_CHECK(glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr));
            SIMPLICIA_GL_CHECK(glDisableVertexAttribArray(1));
            mesh.restGeneration = restGeneration;
            mesh.vao.bind();
        }
        // The transform feedback pass fills it.
        const std::size_t bytes = positions.size() * 2 * sizeof(float);
        if (mesh.positions.size() != bytes) {
            mesh.positions.upload(nullptr, bytes, GL_DYNAMIC_COPY);
        }
    }
    mesh.positions.bind();
    SIMPLICIA_GL_CHECK(glEnableVertexAttribArray(0));
    SIMPLICIA_GL_CHECK(glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr));

    // The rest lattice (hence uv) changes only when the clamp margin grows or the image changes.
    std::vector<float>& uvData = uvScratch;
    uvData.resize(grid.uv.size() * 2);
    const double invW = 1.0 / imageW;
    const double invH = 1.0 / imageH;
    for (std::size_t i = 0; i < grid.uv.size(); ++i) {
        uvData[2 * i] = static_cast<float>(grid.uv[i].x * invW);
        uvData[2 * i + 1] = static_cast<float>(grid.uv[i].y * invH);
    }
    if (uvData != mesh.uvData) {
        mesh.uvs.upload(uvData.data(), uvData.size() * sizeof(float), GL_STATIC_DRAW);
        std::swap(mesh.uvData, uvData);
    }
    mesh.uvs.bind();
    SIMPLICIA_GL_CHECK(glEnableVertexAttribArray(1));
    SIMPLICIA_GL_CHECK(glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr));

    // Indices depend only on the lattice's shape; they keep the rest order that folds are drawn in.
    if (grid.generation != mesh.generation || grid.generation == 0 || grid.indices.size() != mesh.indexCount) {
        mesh.indices.upload(grid.indices.data(), grid.indices.size() * sizeof(std::uint32_t), GL_STATIC_DRAW);
        mesh.generation = grid.generation;
        mesh.indexCount = grid.indices.size();
    }
    mesh.indices.bind();
}

void GlRenderer::Impl::uploadCpuLayer(const Image& warped)
{
    if (!cpuLayer) {
        cpuLayer.emplace();
    }
    cpuLayer->width = width;
    cpuLayer->height = height;
    cpuLayer->texture.bind(0);
    SIMPLICIA_GL_CHECK(glPixelStorei(GL_UNPACK_ALIGNMENT, 4));
    SIMPLICIA_GL_CHECK(glPixelStorei(GL_UNPACK_ROW_LENGTH, 0));
    SIMPLICIA_GL_CHECK(
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, warped.rgba.data()));
    SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST));
    SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST));
    SIMPLICIA_GL_CHECK(glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0));
}

} // namespace simplicia

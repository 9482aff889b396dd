#include "video/video_reader_state.h"

extern "C" {
#include <libavutil/imgutils.h>
#include <libavutil/pixdesc.h>
}

#include <cstddef>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <string>

namespace simplicia::video {

Expected<void> VideoReader::State::convert(const AVFrame* frame, Image& out)
{
    if (auto scaled = scaleToRgba(frame); !scaled) {
        return scaled;
    }
    expandRgba(out);
    return {};
}

Expected<void> VideoReader::State::scaleToRgba(const AVFrame* frame)
{
    const auto pixelFormat = static_cast<AVPixelFormat>(frame->format);
    const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(pixelFormat);
    if (!desc) {
        return std::unexpected(error("the decoder gave pictures in an unknown pixel format"));
    }
    const bool yuv = !(desc->flags & AV_PIX_FMT_FLAG_RGB) && desc->nb_components >= 3;
    int space = frame->colorspace;
    if (space == AVCOL_SPC_UNSPECIFIED || space == AVCOL_SPC_RESERVED || space == AVCOL_SPC_RGB) {
        space = height >= 720 ? SWS_CS_ITU709 : SWS_CS_ITU601;
    }
    const int fullRange = frame->color_range == AVCOL_RANGE_JPEG || pixelFormat == AV_PIX_FMT_YUVJ420P ||
                                  pixelFormat == AV_PIX_FMT_YUVJ422P || pixelFormat == AV_PIX_FMT_YUVJ444P
                              ? 1
                              : 0;
    // More than 8 bits a sample (10-bit footage) goes through 16-bit RGBA, so that the precision is kept.
    const bool deep = desc->comp[0].depth > 8;
    if (!sws || swsWidth != frame->width || swsHeight != frame->height || swsFormat != frame->format ||
        swsSpace != space || swsRange != fullRange) {
        // Bilinear chroma upsampling with full horizontal chroma interpolation and accurate rounding: the picture a
        // careful player shows, not the fastest.
        sws.reset(sws_getContext(frame->width, frame->height, pixelFormat, width, height,
                                 deep ? AV_PIX_FMT_RGBA64 : AV_PIX_FMT_RGBA,
                                 SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr));
        if (!sws) {
            return std::unexpected(
                error(std::string("cannot convert pictures of pixel format ") + desc->name + " to RGB"));
        }
        if (yuv) {
            sws_setColorspaceDetails(sws.get(), sws_getCoefficients(space), fullRange,
                                     sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16, 1 << 16);
        }
        swsWidth = frame->width;
        swsHeight = frame->height;
        swsFormat = frame->format;
        swsSpace = space;
        swsRange = fullRange;
    }
    if (const int stride = FFALIGN(width * (deep ? 8 : 4), 64); !rgba || rgbaStride != stride) {
        rgbaStride = stride;
        rgba.reset(static_cast<std::uint8_t*>(av_malloc(static_cast<std::size_t>(stride) * height)));
        if (!rgba) {
            return std::unexpected(error("out of memory"));
        }
    }
    std::uint8_t* dst[4] = {rgba.get(), nullptr, nullptr, nullptr};
    const int dstStride[4] = {rgbaStride, 0, 0, 0};
    if (sws_scale(sws.get(), frame->data, frame->linesize, 0, frame->height, dst, dstStride) != height) {
        return std::unexpected(error("cannot convert a picture to RGB"));
    }
    rgbaDeep = deep;
    rgbaAlpha = (desc->flags & AV_PIX_FMT_FLAG_ALPHA) != 0;
    return {};
}

void VideoReader::State::expandRgba(Image& out) const
{
    if (out.width != width || out.height != height || out.rgba.size() != static_cast<std::size_t>(width) * height * 4) {
        out = Image(width, height);
    }
    const bool alpha = rgbaAlpha;
    if (rgbaDeep) {
        // As OpenImageIO turns a 16-bit file into floats.
        constexpr float kScale = 1.0f / 65535.0f;
        for (int y = 0; y < height; ++y) {
            const std::uint8_t* row = rgba.get() + static_cast<std::ptrdiff_t>(y) * rgbaStride;
            const auto* p = reinterpret_cast<const std::uint16_t*>(row);
            float* q = out.rgba.data() + static_cast<std::size_t>(y) * width * 4;
            for (int x = 0; x < width * 4; x += 4) {
                const float a = alpha ? static_cast<float>(p[x + 3]) * kScale : 1.0f;
                q[x] = static_cast<float>(p[x]) * kScale * a;
                q[x + 1] = static_cast<float>(p[x + 1]) * kScale * a;
                q[x + 2] = static_cast<float>(p[x + 2]) * kScale * a;
                q[x + 3] = a;
            }
        }
        return;
    }
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* p = rgba.get() + static_cast<std::ptrdiff_t>(y) * rgbaStride;
        float* q = out.rgba.data() + static_cast<std::size_t>(y) * width * 4;
        if (!alpha) {
            int x = 0;
#if defined(__SSE2__)
            // Four pixels at a time: float(v) * (1 / 255), toFloat's value, with alpha set to 1.
            const __m128i zero = _mm_setzero_si128();
            const __m128 scale = _mm_set1_ps(1.0f / 255.0f);
            const __m128 colour = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
            const __m128 opaque = _mm_setr_ps(0.0f, 0.0f, 0.0f, 1.0f);
            for (; x + 16 <= width * 4; x += 16) {
                const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + x));
                const __m128i lo = _mm_unpacklo_epi8(b, zero), hi = _mm_unpackhi_epi8(b, zero);
                const __m128i words[4] = {_mm_unpacklo_epi16(lo, zero), _mm_unpackhi_epi16(lo, zero),
                                          _mm_unpacklo_epi16(hi, zero), _mm_unpackhi_epi16(hi, zero)};
                for (int k = 0; k < 4; ++k) {
                    const __m128 v = _mm_mul_ps(_mm_cvtepi32_ps(words[k]), scale);
                    _mm_storeu_ps(q + x + 4 * k, _mm_or_ps(_mm_and_ps(v, colour), opaque));
                }
            }
#endif
            for (; x < width * 4; x += 4) {
                q[x] = toFloat[p[x]];
                q[x + 1] = toFloat[p[x + 1]];
                q[x + 2] = toFloat[p[x + 2]];
                q[x + 3] = 1.0f;
            }
        } else {
            // Straight alpha from swscale; Simplicia's images are premultiplied (as image_io premultiplies a PNG).
            for (int x = 0; x < width * 4; x += 4) {
                const float a = toFloat[p[x + 3]];
                q[x] = toFloat[p[x]] * a;
                q[x + 1] = toFloat[p[x + 1]] * a;
                q[x + 2] = toFloat[p[x + 2]] * a;
                q[x + 3] = a;
            }
        }
    }
}

} // namespace simplicia::video

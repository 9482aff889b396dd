#include "video/frame_ops.h"

#include "core/parallel.h"

#include <algorithm>
#include <cmath>

namespace simplicia::video {

FitRect fitRect(int srcW, int srcH, int dstW, int dstH)
{
    const double scale = std::min(static_cast<double>(dstW) / srcW, static_cast<double>(dstH) / srcH);
    FitRect r;
    r.width = std::clamp(static_cast<int>(std::lround(srcW * scale)), 1, dstW);
    r.height = std::clamp(static_cast<int>(std::lround(srcH * scale)), 1, dstH);
    r.x = (dstW - r.width) / 2;
    r.y = (dstH - r.height) / 2;
    return r;
}

namespace {

// Tent-filter taps for resampling n source samples to m: for each output sample, (first index, weights).
struct Taps {
    std::vector<int> first;
    std::vector<int> count;
    std::vector<float> weights; // count[i] weights per output sample, at offsets[i]
    std::vector<std::size_t> offsets;
};

Taps makeTaps(int n, int m)
{
    Taps taps;
    const double step = static_cast<double>(n) / m; // source pixels per output pixel
    const double radius = std::max(1.0, step);
    for (int i = 0; i < m; ++i) {
        const double centre = (i + 0.5) * step; // in source pixel coordinates
        const int lo = std::max(0, static_cast<int>(std::floor(centre - radius)));
        const int hi = std::min(n - 1, static_cast<int>(std::ceil(centre + radius)));
        taps.first.push_back(lo);
        taps.offsets.push_back(taps.weights.size());
        double sum = 0.0;
        std::vector<double> w;
        for (int k = lo; k <= hi; ++k) {
            const double d = std::abs((k + 0.5) - centre) / radius;
            const double wk = std::max(0.0, 1.0 - d);
            w.push_back(wk);
            sum += wk;
        }
        if (sum <= 0.0) { // cannot happen for radius >= 1, kept for safety
            w.assign(w.size(), 0.0);
            w[0] = 1.0;
            sum = 1.0;
        }
        for (double wk : w) {
            taps.weights.push_back(static_cast<float>(wk / sum));
        }
        taps.count.push_back(static_cast<int>(w.size()));
    }
    return taps;
}

} // namespace

Image fitImage(const Image& src, int dstW, int dstH, glm::vec4 pad)
{
    if (src.width == dstW && src.height == dstH) {
        return src;
    }
    const FitRect r = fitRect(src.width, src.height, dstW, dstH);
    const Taps tx = makeTaps(src.width, r.width);
    const Taps ty = makeTaps(src.height, r.height);
    // Horizontal pass: src.height rows of r.width, then vertical into the output.
    Image mid(r.width, src.height);
    parallelFor(static_cast<std::size_t>(src.height), [&](std::size_t b, std::size_t e) {
        for (std::size_t y = b; y < e; ++y) {
            for (int x = 0; x < r.width; ++x) {
                glm::vec4 acc(0.0f);
                const std::size_t o = tx.offsets[x];
                for (int k = 0; k < tx.count[x]; ++k) {
                    acc += tx.weights[o + k] * src.at(tx.first[x] + k, static_cast<int>(y));
                }
                mid.set(x, static_cast<int>(y), acc);
            }
        }
    });
    Image out(dstW, dstH, pad);
    parallelFor(static_cast<std::size_t>(r.height), [&](std::size_t b, std::size_t e) {
        for (std::size_t y = b; y < e; ++y) {
            const std::size_t o = ty.offsets[y];
            for (int x = 0; x < r.width; ++x) {
                glm::vec4 acc(0.0f);
                for (int k = 0; k < ty.count[y]; ++k) {
                    acc += ty.weights[o + k] * mid.at(x, ty.first[y] + k);
                }
                out.set(r.x + x, r.y + static_cast<int>(y), acc);
            }
        }
    });
    return out;
}

void toRgba8(const Image& src, bool straight, int outW, int outH, std::vector<std::uint8_t>& out)
{
    out.resize(static_cast<std::size_t>(outW) * outH * 4);
    toRgba8(src, straight, outW, outH, std::span<std::uint8_t>(out));
}

void toRgba8(const Image& src, bool straight, int outW, int outH, std::span<std::uint8_t> out)
{
    if (outW <= 0 || outH <= 0 || src.empty() || out.size() < static_cast<std::size_t>(outW) * outH * 4) {
        return;
    }
    const auto quant = quantizeUnit8;
    parallelFor(
        static_cast<std::size_t>(outH),
        [&](std::size_t b, std::size_t e) {
            for (std::size_t y = b; y < e; ++y) {
                const int sy = std::min(static_cast<int>(y), src.height - 1);
                std::uint8_t* row = out.data() + y * static_cast<std::size_t>(outW) * 4;
                for (int x = 0; x < outW; ++x) {
                    const float* p = src.rgba.data() + src.index(std::min(x, src.width - 1), sy);
                    float r = p[0], g = p[1], bl = p[2];
                    const float a = p[3];
                    if (straight) {
                        const float k = a > 0.0f ? 1.0f / a : 0.0f;
                        r *= k;
                        g *= k;
                        bl *= k;
                    }
                    row[4 * x + 0] = quant(r);
                    row[4 * x + 1] = quant(g);
                    row[4 * x + 2] = quant(bl);
                    row[4 * x + 3] = quant(straight ? a : 1.0f);
                }
            }
        },
        16);
}

} // namespace simplicia::video

#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <sys/mman.h>

namespace simplicia {

void* allocateBuffer(std::size_t bytes)
{
    constexpr std::size_t kHuge = 2u << 20;
    constexpr std::size_t kLarge = 4u << 20;
    if (bytes < kLarge) {
        void* p = std::malloc(bytes > 0 ? bytes : 1);
        if (p == nullptr) {
            throw std::bad_alloc();
        }
        return p;
    }
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (p == nullptr) {
        throw std::bad_alloc();
    }
    ::madvise(p, rounded, MADV_HUGEPAGE); // a hint: without it the block still works, with 4 KiB pages
    return p;
}

void freeBuffer(void* p) noexcept
{
    std::free(p);
}

Image::Image(int w, int h, glm::vec4 fill)
    : width(w)
    , height(h)
    , rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)
{
    if (fill == glm::vec4(0.0f)) {
        return; // the vector is zero-initialised already
    }
    for (std::size_t i = 0; i < rgba.size(); i += 4) {
        rgba[i + 0] = fill.r;
        rgba[i + 1] = fill.g;
        rgba[i + 2] = fill.b;
        rgba[i + 3] = fill.a;
    }
}

glm::vec4 Image::at(int x, int y) const
{
    const float* p = &rgba[index(x, y)];
    return {p[0], p[1], p[2], p[3]};
}

void Image::set(int x, int y, glm::vec4 c)
{
    float* p = &rgba[index(x, y)];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    p[3] = c.a;
}

glm::vec4 Image::sampleBilinear(double x, double y) const
{
    glm::vec4 out;
    sampleBilinearInto(x, y, &out[0]);
    return out;
}

void Image::sampleClamped(double fx, double fy, float* out) const
{
    // Past the last texel (or before the first) both taps are the edge texel, so the coordinate can be clamped
    // to [-1, size] first, which keeps it small enough for an integer floor without libm.
    const auto floorSmall = [](double v) {
        const double t = static_cast<double>(static_cast<int>(v));
        return t > v ? t - 1.0 : t;
    };
    fx = std::clamp(fx, -1.0, static_cast<double>(width));
    fy = std::clamp(fy, -1.0, static_cast<double>(height));
    const double x0f = floorSmall(fx);
    const double y0f = floorSmall(fy);
    const float tx = static_cast<float>(fx - x0f);
    const float ty = static_cast<float>(fy - y0f);
    const double maxX = width - 1;
    const double maxY = height - 1;
    const int x0 = static_cast<int>(std::clamp(x0f, 0.0, maxX));
    const int x1 = static_cast<int>(std::clamp(x0f + 1.0, 0.0, maxX));
    const int y0 = static_cast<int>(std::clamp(y0f, 0.0, maxY));
    const int y1 = static_cast<int>(std::clamp(y0f + 1.0, 0.0, maxY));
    sampleTexels(x0, x1, y0, y1, tx, ty, out);
}

void Image::sampleTexels(int x0, int x1, int y0, int y1, float tx, float ty, float* out) const
{
    const float* p00 = &rgba[index(x0, y0)];
    const float* p10 = &rgba[index(x1, y0)];
    const float* p01 = &rgba[index(x0, y1)];
    const float* p11 = &rgba[index(x1, y1)];
    for (int c = 0; c < 4; ++c) {
        const float top = p00[c] + (p10[c] - p00[c]) * tx;
        const float bottom = p01[c] + (p11[c] - p01[c]) * tx;
        out[c] = top + (bottom - top) * ty;
    }
}

} // namespace simplicia

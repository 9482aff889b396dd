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
    const double fx = x - 0.5;
    const double fy = y - 0.5;
    const double x0f = std::floor(fx);
    const double y0f = std::floor(fy);
    const float tx = static_cast<float>(fx - x0f);
    const float ty = static_cast<float>(fy - y0f);
    int x0, x1, y0, y1;
    if (x0f >= 0.0 && y0f >= 0.0 && x0f < width - 1 && y0f < height - 1) {
        x0 = static_cast<int>(x0f);
        y0 = static_cast<int>(y0f);
        x1 = x0 + 1;
        y1 = y0 + 1;
    } else {
        // Clamp in double first: coordinates far outside must not overflow an int.
        const double maxX = width - 1;
        const double maxY = height - 1;
        x0 = static_cast<int>(std::clamp(x0f, 0.0, maxX));
        x1 = static_cast<int>(std::clamp(x0f + 1.0, 0.0, maxX));
        y0 = static_cast<int>(std::clamp(y0f, 0.0, maxY));
        y1 = static_cast<int>(std::clamp(y0f + 1.0, 0.0, maxY));
    }
    const float* p00 = &rgba[index(x0, y0)];
    const float* p10 = &rgba[index(x1, y0)];
    const float* p01 = &rgba[index(x0, y1)];
    const float* p11 = &rgba[index(x1, y1)];
    glm::vec4 out;
    for (int c = 0; c < 4; ++c) {
        const float top = p00[c] + (p10[c] - p00[c]) * tx;
        const float bottom = p01[c] + (p11[c] - p01[c]) * tx;
        out[c] = top + (bottom - top) * ty;
    }
    return out;
}

} // namespace simplicia

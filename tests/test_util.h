#pragma once
// Helpers shared by the test suites.
#include "core/image.h"

#include <cmath>
#include <limits>
#include <random>

namespace simplicia::test {

/// PSNR in dB over RGBA, values in [0, 1]; infinity for identical images.
inline double psnr(const Image& a, const Image& b)
{
    if (a.width != b.width || a.height != b.height) {
        return -1.0;
    }
    double se = 0.0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) {
        const double d = static_cast<double>(a.rgba[i]) - static_cast<double>(b.rgba[i]);
        se += d * d;
    }
    if (se == 0.0) {
        return std::numeric_limits<double>::infinity();
    }
    const double mse = se / static_cast<double>(a.rgba.size());
    return 10.0 * std::log10(1.0 / mse);
}

/// An opaque image whose red and green channels encode the pixel centre: r = x / w, g = y / h (exact under
/// bilinear sampling inside the image, since the ramp is linear), blue a checker for looking at.
inline Image coordinateImage(int w, int h)
{
    Image img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float b = ((x / 8 + y / 8) % 2) ? 1.0f : 0.0f;
            img.set(x, y, glm::vec4(static_cast<float>((x + 0.5) / w), static_cast<float>((y + 0.5) / h), b, 1.0f));
        }
    }
    return img;
}

/// An opaque image of 8-bit values (as a decoded 8-bit file would be): random, reproducible.
inline Image random8BitImage(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> dist(0, 255);
    Image img(w, h);
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            img.rgba[i + c] = static_cast<float>(dist(rng)) / 255.0f;
        }
        img.rgba[i + 3] = 1.0f;
    }
    return img;
}

} // namespace simplicia::test

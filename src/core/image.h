#pragma once
// An RGBA image in floats, rows top to bottom. Colour values are the file's own (sRGB-encoded for photos).
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace simplicia {

/// The largest image or canvas Simplicia accepts: 16384 x 16384 pixels at most, and 32768 on either side.
/// Checked against a file's declared size before any pixel buffer is allocated.
inline constexpr std::int64_t kMaxPixels = 16384LL * 16384LL;
inline constexpr int kMaxSide = 32768;

struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgba; ///< width * height * 4, row-major from the top

    Image() = default;
    Image(int w, int h, glm::vec4 fill = glm::vec4(0.0f));

    bool empty() const { return width <= 0 || height <= 0; }
    std::size_t index(int x, int y) const { return (static_cast<std::size_t>(y) * width + x) * 4; }
    glm::vec4 at(int x, int y) const;
    void set(int x, int y, glm::vec4 c);

    /// Bilinear sample at continuous pixel coordinates (pixel centres at +0.5), clamped to the edge:
    /// the same as GL_LINEAR with GL_CLAMP_TO_EDGE on a texture of this image.
    glm::vec4 sampleBilinear(double x, double y) const;
};

} // namespace simplicia

#pragma once
// An RGBA image in floats, rows top to bottom. Colour values are the file's own (sRGB-encoded for photos).
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace simplicia {

/// Storage of large buffers (pixel buffers, the field cache's columns): from 4 MiB up, 2 MiB-aligned blocks with
/// transparent huge pages asked for (madvise), below that plain malloc; not zero-filled; released by freeBuffer.
/// A 2048^2 float canvas is 64 MB: with 4 KiB pages its first touch takes 16k page faults, which on this
/// project's virtual machine cost more than rendering the frame (bench/README.md); with huge pages it takes 32.
void* allocateBuffer(std::size_t bytes);
void freeBuffer(void* p) noexcept;

template <class T>
struct PixelAllocator {
    using value_type = T;
    PixelAllocator() = default;
    template <class U>
    PixelAllocator(const PixelAllocator<U>&) noexcept
    {
    }
    T* allocate(std::size_t n) { return static_cast<T*>(allocateBuffer(n * sizeof(T))); }
    void deallocate(T* p, std::size_t) noexcept { freeBuffer(p); }
    template <class U>
    bool operator==(const PixelAllocator<U>&) const noexcept
    {
        return true;
    }
};

using PixelBuffer = std::vector<float, PixelAllocator<float>>;

/// The largest image or canvas Simplicia accepts: 16384 x 16384 pixels at most, and 32768 on either side.
/// Checked against a file's declared size before any pixel buffer is allocated.
inline constexpr std::int64_t kMaxPixels = 16384LL * 16384LL;
inline constexpr int kMaxSide = 32768;

struct Image {
    int width = 0;
    int height = 0;
    PixelBuffer rgba; ///< width * height * 4, row-major from the top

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

#pragma once
// An RGBA image in floats, rows top to bottom. Colour values are the file's own (sRGB-encoded for photos).
#include <glm/vec4.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace simplicia {

/// Storage of large buffers (pixel buffers, the field cache's columns): from 4 MiB up, 2 MiB-aligned blocks with
/// transparent huge pages asked for (madvise), below that plain malloc; not zero-filled; released by freeBuffer.
/// A 2048^2 float canvas is 64 MB: with 4 KiB pages its first touch takes 16k page faults, which on this
/// project's virtual machine cost more than rendering the frame (bench/README.md); with huge pages it takes 32.
void* allocateBuffer(std::size_t bytes);
void freeBuffer(void* p) noexcept;
/// The same for a block of `bytes` from allocateBuffer; up to four large blocks (of at most 64 MiB, together at most
/// 128 MiB) are kept and
/// handed to the next allocateBuffer of the same size instead of going back to the system, because a clip
/// allocates a canvas of the same size every frame.
void freeBuffer(void* p, std::size_t bytes) noexcept;

/// Process-wide heap settings for rendering, called first thing by the simplicia executable and the benchmarks:
/// blocks under 64 MiB come from the heap and freed memory stays there (up to 64 MiB) instead of being unmapped,
/// so the temporaries of a lattice build or of every frame of a clip (a few MB each) do not fault their pages
/// in afresh each time. glibc's default maps each block over its (moving) threshold anew: a 1024^2 still's
/// adaptive lattice, built over and over (the benchmark; the editor rebuilds one on every source edit), builds
/// almost twice as slowly that way (docs/performance.md).
void configureHeapForRendering();
/// Gives the pages of the heap's free blocks back to the system (glibc's malloc_trim; elsewhere nothing). Called
/// once a long clip's project is loaded: its parse tree is freed by then, in blocks between the model's, where the
/// heap keeps them resident otherwise (docs/performance.md, "Long clips").
void releaseFreeHeap();
/// Grows the heap by 256 MiB of address space (no memory until it is touched) and asks the kernel for transparent
/// huge pages over it (madvise), once per process, and from then on keeps up to 512 MiB of freed memory at the
/// heap's top (so that the range stays the heap's). Called by `simplicia render` before a still (after
/// releaseFreeHeap; a clip reuses its memory from frame to frame and is left as it was) and by the still
/// benchmarks. A one-off still's memory is all new (the decoded image, the lattice, its triangles, the field's
/// scratch), and on this project's virtual machine a fresh 4 KiB page costs about 10 us to fault in (a 16 MB
/// buffer 40 ms from malloc, 1.5-3 ms in huge pages): with the range advised, a 2048^2 / 100-feature still's own
/// 4 KiB faults fall from about 7,000 to 1,000 and `simplicia render` of it takes 141-159 ms instead of 191-292
/// (docs/performance.md, "Memory"). Nothing under the sanitizers, whose allocator is not the heap.
void reserveHugePageHeap();

template <class T>
struct PixelAllocator {
    using value_type = T;
    PixelAllocator() = default;
    template <class U>
    PixelAllocator(const PixelAllocator<U>&) noexcept
    {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocateBuffer(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { freeBuffer(p, n * sizeof(T)); }
    /// Elements are default-initialised (left as they are: floats and bytes), not zeroed: a buffer is written by
    /// whoever asked for it (Image fills its own), and zeroing 64 MB costs a still ~10 ms.
    template <class U>
    void construct(U* p) noexcept
    {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args)
    {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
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

/// A channel value in [0, 1] to 8 bits, rounded to nearest (out-of-range values clamp): the one quantisation of
/// every 8-bit output.
inline std::uint8_t quantizeUnit8(float v)
{
    return static_cast<std::uint8_t>(std::clamp(v * 255.0f + 0.5f, 0.0f, 255.0f));
}

struct Image {
    int width = 0;
    int height = 0;
    PixelBuffer rgba; ///< width * height * 4, row-major from the top

    Image() = default;
    Image(int w, int h, glm::vec4 fill = glm::vec4(0.0f));
    /// An image whose pixels are left unset, for a writer that sets every one (the rasterisers).
    static Image uninitialized(int w, int h);

    bool empty() const { return width <= 0 || height <= 0; }
    std::size_t index(int x, int y) const { return (static_cast<std::size_t>(y) * width + x) * 4; }
    glm::vec4 at(int x, int y) const;
    void set(int x, int y, glm::vec4 c);

    /// Bilinear sample at continuous pixel coordinates (pixel centres at +0.5), clamped to the edge:
    /// the same as GL_LINEAR with GL_CLAMP_TO_EDGE on a texture of this image.
    glm::vec4 sampleBilinear(double x, double y) const;
    /// The same sample written to out[0..3]; inline for the rasterisers' inner loops (no libm floor, no branch
    /// for the border).
    inline void sampleBilinearInto(double x, double y, float* out) const;
#if defined(__SSE2__)
    /// The same sample as four floats in a register.
    inline __m128 sampleBilinearPs(double x, double y) const;
#endif
};

#if defined(__SSE2__)
/// A texture's pixels as the rasteriser's inner loop holds them: plain values it can keep in registers (an 8-bit
/// store may alias anything reached through a reference, which would make the loop reload them every pixel).
struct TexelView {
    const float* rgba;
    int width;
    int height;
};

/// Image::sampleBilinearPs on a view.
inline __m128 sampleBilinearPs(TexelView t, double x, double y)
{
    // As Image::sampleBilinearInto's loop (the same operations, no FMA: the same results). Clamp to edge: a
    // coordinate before the first texel centre or past the last samples that texel alone.
    const double maxX = t.width - 1, maxY = t.height - 1;
    const double fx = x - 0.5 > 0.0 ? (x - 0.5 < maxX ? x - 0.5 : maxX) : 0.0;
    const double fy = y - 0.5 > 0.0 ? (y - 0.5 < maxY ? y - 0.5 : maxY) : 0.0;
    const int x0 = static_cast<int>(fx);
    const int y0 = static_cast<int>(fy);
    const float tx = static_cast<float>(fx - x0);
    const float ty = static_cast<float>(fy - y0);
    const std::size_t dx = x0 + 1 < t.width ? 4 : 0;
    const std::size_t dy = y0 + 1 < t.height ? static_cast<std::size_t>(t.width) * 4 : 0;
    const float* p00 = t.rgba + (static_cast<std::size_t>(y0) * t.width + x0) * 4;
    const float* p01 = p00 + dy;
    const __m128 a = _mm_loadu_ps(p00), b = _mm_loadu_ps(p00 + dx);
    const __m128 c = _mm_loadu_ps(p01), d = _mm_loadu_ps(p01 + dx);
    const __m128 vx = _mm_set1_ps(tx);
    const __m128 top = _mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), vx));
    const __m128 bottom = _mm_add_ps(c, _mm_mul_ps(_mm_sub_ps(d, c), vx));
    return _mm_add_ps(top, _mm_mul_ps(_mm_sub_ps(bottom, top), _mm_set1_ps(ty)));
}

/// The same for a point strictly inside the texel centres' box (0.5 < x < width - 0.5, and so for y), where
/// clamping changes nothing: the same operations without the clamps.
inline __m128 sampleBilinearInteriorPs(TexelView t, double x, double y)
{
    const double fx = x - 0.5;
    const double fy = y - 0.5;
    const int x0 = static_cast<int>(fx);
    const int y0 = static_cast<int>(fy);
    const float tx = static_cast<float>(fx - x0);
    const float ty = static_cast<float>(fy - y0);
    const float* p00 = t.rgba + (static_cast<std::size_t>(y0) * t.width + x0) * 4;
    const float* p01 = p00 + static_cast<std::size_t>(t.width) * 4;
    const __m128 a = _mm_loadu_ps(p00), b = _mm_loadu_ps(p00 + 4);
    const __m128 c = _mm_loadu_ps(p01), d = _mm_loadu_ps(p01 + 4);
    const __m128 vx = _mm_set1_ps(tx);
    const __m128 top = _mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), vx));
    const __m128 bottom = _mm_add_ps(c, _mm_mul_ps(_mm_sub_ps(d, c), vx));
    return _mm_add_ps(top, _mm_mul_ps(_mm_sub_ps(bottom, top), _mm_set1_ps(ty)));
}

inline __m128 Image::sampleBilinearPs(double x, double y) const
{
    return simplicia::sampleBilinearPs(TexelView{rgba.data(), width, height}, x, y);
}
#endif

inline void Image::sampleBilinearInto(double x, double y, float* out) const
{
#if defined(__SSE2__)
    _mm_storeu_ps(out, sampleBilinearPs(x, y));
#else
    // Clamp to edge. A coordinate before the first texel centre or past the last samples that texel alone, which
    // is the sample at the clamped coordinate: so clamp first (NaN goes to 0) and truncate (floor, as it is >= 0).
    const double maxX = width - 1, maxY = height - 1;
    const double fx = x - 0.5 > 0.0 ? (x - 0.5 < maxX ? x - 0.5 : maxX) : 0.0;
    const double fy = y - 0.5 > 0.0 ? (y - 0.5 < maxY ? y - 0.5 : maxY) : 0.0;
    const int x0 = static_cast<int>(fx);
    const int y0 = static_cast<int>(fy);
    const float tx = static_cast<float>(fx - x0);
    const float ty = static_cast<float>(fy - y0);
    const std::size_t dx = x0 + 1 < width ? 4 : 0;
    const std::size_t dy = y0 + 1 < height ? static_cast<std::size_t>(width) * 4 : 0;
    const float* p00 = &rgba[index(x0, y0)];
    const float* p01 = p00 + dy;
    for (int k = 0; k < 4; ++k) {
        const float top = p00[k] + (p00[k + dx] - p00[k]) * tx;
        const float bottom = p01[k] + (p01[k + dx] - p01[k]) * tx;
        out[k] = top + (bottom - top) * ty;
    }
#endif
}

} // namespace simplicia

#include "core/image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <utility>

#include <sys/mman.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace simplicia {

namespace {

constexpr std::size_t kHuge = 2u << 20;
constexpr std::size_t kLarge = 4u << 20;

// Freed large blocks kept for the next allocation of the same rounded size: a clip renders a canvas a frame, and
// a fresh block costs page faults and the kernel's zeroing every time. Up to four blocks of up to 64 MiB (a 2048^2
// float canvas) are kept, together never more than 128 MiB: a frame that frees its mip levels before its canvas
// (a one-off still: level 0, level 1, then the canvas) finds all three again the next time.
constexpr std::size_t kMaxCachedBlock = 64u << 20;
constexpr std::size_t kMaxCachedBytes = 128u << 20;
struct FreeBlock {
    void* p = nullptr;
    std::size_t bytes = 0;
};
std::mutex g_freeMutex;
FreeBlock g_freeBlocks[4];

std::size_t roundedSize(std::size_t bytes)
{
    return (bytes + kHuge - 1) / kHuge * kHuge;
}

} // namespace

void* allocateBuffer(std::size_t bytes)
{
    if (bytes < kLarge) {
        void* p = std::malloc(bytes > 0 ? bytes : 1);
        if (p == nullptr) {
            throw std::bad_alloc();
        }
        return p;
    }
    const std::size_t rounded = roundedSize(bytes);
    {
        const std::lock_guard lock(g_freeMutex);
        for (FreeBlock& b : g_freeBlocks) {
            if (b.p != nullptr && b.bytes == rounded) {
                b.bytes = 0;
                return std::exchange(b.p, nullptr);
            }
        }
    }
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

void freeBuffer(void* p, std::size_t bytes) noexcept
{
    if (p != nullptr && bytes >= kLarge && roundedSize(bytes) <= kMaxCachedBlock) {
        const std::lock_guard lock(g_freeMutex);
        std::size_t held = 0;
        for (const FreeBlock& b : g_freeBlocks) {
            held += b.bytes;
        }
        if (held + roundedSize(bytes) <= kMaxCachedBytes) {
            for (FreeBlock& b : g_freeBlocks) {
                if (b.p == nullptr) {
                    b = {p, roundedSize(bytes)};
                    return;
                }
            }
        }
    }
    std::free(p);
}

void configureHeapForRendering()
{
#if defined(__GLIBC__)
    ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
    ::mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

void reserveHugePageHeap()
{
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    static std::once_flag once;
    std::call_once(once, [] {
        // Blocks below M_MMAP_THRESHOLD come from the heap's top: allocated, they move the break by their size; the
        // range between the two breaks is advised, then they are freed into the top, which keeps the range (the
        // trim threshold is above it) for the allocations that follow.
        constexpr std::size_t kBlock = 32u << 20;
        constexpr int kBlocks = 8;
        ::mallopt(M_TRIM_THRESHOLD, 512 << 20); // above the range, which the frees below must not give back
        char* const before = static_cast<char*>(::sbrk(0));
        void* blocks[kBlocks] = {};
        for (void*& b : blocks) {
            b = std::malloc(kBlock);
        }
        char* const after = static_cast<char*>(::sbrk(0));
        const auto from = (reinterpret_cast<std::uintptr_t>(before) + kHuge - 1) / kHuge * kHuge;
        const auto to = reinterpret_cast<std::uintptr_t>(after);
        if (before != reinterpret_cast<char*>(-1) && to > from) {
            ::madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE); // a hint, as in allocateBuffer
        }
        for (int i = kBlocks - 1; i >= 0; --i) {
            std::free(blocks[i]);
        }
    });
#endif
}

void releaseFreeHeap()
{
#if defined(__GLIBC__)
    ::malloc_trim(0);
#endif
}

Image Image::uninitialized(int w, int h)
{
    Image img;
    img.width = w;
    img.height = h;
    img.rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4); // PixelAllocator: not zeroed
    return img;
}

Image::Image(int w, int h, glm::vec4 fill)
    : width(w)
    , height(h)
    , rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)
{
    if (fill == glm::vec4(0.0f)) {
        std::fill(rgba.begin(), rgba.end(), 0.0f); // PixelAllocator leaves the buffer as it comes
        return;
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

} // namespace simplicia
